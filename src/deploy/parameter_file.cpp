#include "t3tune/deploy/parameter_file.hpp"

#include <cmath>
#include <cstring>
#include <ctime>
#include <set>
#include <sstream>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/io/sim_config.hpp"

namespace t3tune {
namespace {

using nlohmann::json;

// One reader per JSON object: typed getters that name the key on failure, and a final check that no key was
// left unread (unknown keys are refused where the object is a closed set).
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string source, std::string key) : j_(j), source_(std::move(source)), key_(std::move(key)) {
    if (!j_.is_object()) throw InputError::AtKey(source_, key_, "expected a JSON object, got " + Brief(j_));
  }

  const json& Get(const std::string& name) {
    auto it = j_.find(name);
    if (it == j_.end()) throw InputError::AtKey(source_, Key(name), "missing");
    read_.insert(name);
    return *it;
  }
  bool Has(const std::string& name) const { return j_.contains(name); }
  std::string String(const std::string& name) {
    const json& v = Get(name);
    if (!v.is_string()) throw Error(name, "expected a string, got " + Brief(v));
    return v.get<std::string>();
  }
  bool Bool(const std::string& name) {
    const json& v = Get(name);
    if (!v.is_boolean()) throw Error(name, "expected true or false, got " + Brief(v));
    return v.get<bool>();
  }
  double Number(const std::string& name) {
    const json& v = Get(name);
    if (!v.is_number()) throw Error(name, "expected a number, got " + Brief(v));
    return v.get<double>();
  }
  double Positive(const std::string& name) {
    const double v = Number(name);
    if (!(v > 0.0) || !std::isfinite(v)) throw Error(name, FormatDouble(v) + " must be finite and > 0");
    return v;
  }
  template <typename E>
  E Enum(const std::string& name, bool (*from)(const std::string&, E*), std::initializer_list<const char*> names) {
    const json& v = Get(name);
    E e{};
    if (!v.is_string() || !from(v.get<std::string>(), &e)) {
      std::string list;
      for (const char* n : names) list += std::string(list.empty() ? "" : " | ") + n;
      throw Error(name, "expected " + list + ", got " + Brief(v));
    }
    return e;
  }
  void RejectUnknown() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (read_.count(it.key()) == 0) throw InputError::AtKey(source_, Key(it.key()), "unknown key");
    }
  }
  InputError Error(const std::string& name, const std::string& what) const {
    return InputError::AtKey(source_, Key(name), what);
  }
  std::string Key(const std::string& name) const { return key_.empty() ? name : key_ + "." + name; }

  static std::string Brief(const json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
  }

 private:
  const json& j_;
  std::string source_, key_;
  std::set<std::string> read_;
};

json ProvenanceToJson(const ParameterProvenance& p) {
  json j;
  j["tool_version"] = p.tool_version;
  j["date"] = p.date;
  j["spec"] = p.spec;
  j["seed"] = p.seed ? json(*p.seed) : json(nullptr);
  j["cost"] = p.cost ? json(*p.cost) : json(nullptr);
  j["source"] = p.source;
  return j;
}

ParameterProvenance ProvenanceFromJson(const json& j, const std::string& source) {
  ObjectReader r(j, source, "provenance");
  ParameterProvenance p;
  p.tool_version = r.String("tool_version");
  p.date = r.String("date");
  p.spec = r.String("spec");
  p.source = r.String("source");
  const json& seed = r.Get("seed");
  if (seed.is_number_unsigned()) {
    p.seed = seed.get<std::uint64_t>();
  } else if (!seed.is_null()) {
    throw r.Error("seed", "expected a non-negative integer or null, got " + ObjectReader::Brief(seed));
  }
  const json& cost = r.Get("cost");
  if (cost.is_number() && std::isfinite(cost.get<double>())) {
    p.cost = cost.get<double>();
  } else if (!cost.is_null()) {
    throw r.Error("cost", "expected a finite number or null, got " + ObjectReader::Brief(cost));
  }
  return p;  // extra provenance keys are allowed: it is information, not configuration
}

std::string KnownGainNames() {
  std::string s;
  for (const GainInfo& info : ControllerGainInfo()) s += std::string(s.empty() ? "" : ", ") + info.name;
  return s;
}

// Every gain present, none unknown, each in range (or equal to the preset's literal value: presets such as
// `paper` keep their numbers exactly, see ControllerGains::SetUnchecked).
ControllerGains GainsFromJson(const json& j, const std::string& source, const ControllerConfig& config) {
  const ControllerGains& preset_gains = config.gains;
  ObjectReader r(j, source, "controller.gains");
  ControllerGains g = preset_gains;
  for (auto it = j.begin(); it != j.end(); ++it) {
    GainId id;
    if (!StringToGainId(it.key(), &id)) {
      throw r.Error(it.key(), "unknown gain (known: " + KnownGainNames() + ")");
    }
  }
  for (const GainInfo& info : ControllerGainInfo()) {
    if (!r.Has(info.name) && !GainInUse(config, info.id)) continue;  // an optional law's gain, law off
    if (!r.Has(info.name)) throw r.Error(info.name, "missing gain (a parameter file lists every gain in use)");
    const double v = r.Number(info.name);
    const bool in_range = std::isfinite(v) && v >= info.lower && v <= info.upper;
    if (!in_range && v != preset_gains[info.id]) {
      throw r.Error(info.name, FormatDouble(v) + " out of range [" + FormatDouble(info.lower) + ", " +
                                   FormatDouble(info.upper) + "]");
    }
    g.SetUnchecked(info.id, v);
  }
  return g;
}

ControllerParts PartsFromJson(const json& j, const std::string& source) {
  ObjectReader r(j, source, "controller.parts");
  ControllerParts p;
  p.feedforward = r.Bool("feedforward");
  p.optimal = r.Bool("optimal");
  p.compensator = r.Bool("compensator");
  p.estimator = r.Bool("estimator");
  p.adaptation = r.Bool("adaptation");
  p.saturation = r.Bool("saturation");
  r.RejectUnknown();
  return p;
}

ControllerConfig ControllerFromJson(const json& j, const json& model_json, const std::string& source) {
  ObjectReader r(j, source, "controller");
  const ControllerPreset preset =
      r.Enum<ControllerPreset>("preset", StringToControllerPreset, {"default", "paper", "hold_manifold"});
  ControllerConfig c = MakeControllerConfig(preset);
  c.ts = r.Positive("ts");
  c.u_max = r.Positive("u_max");
  c.parts = PartsFromJson(r.Get("parts"), source);
  c.optimal_inputs = r.Enum<OptimalInputs>("optimal_inputs", StringToOptimalInputs, {"both", "u1"});
  c.compensator_channel =
      r.Enum<CompensatorChannel>("compensator_channel", StringToCompensatorChannel, {"u1", "u2"});
  c.couple_u1 = r.Bool("couple_u1");
  c.compensator_zeta = r.Bool("compensator_zeta");
  c.anti_windup = r.Bool("anti_windup");
  c.sigma_dot_source = r.Enum<SigmaDotSource>("sigma_dot_source", StringToSigmaDotSource, {"model", "filtered"});
  c.adaptation_signal = r.Enum<AdaptationSignal>("adaptation_signal", StringToAdaptationSignal,
                                                 {"prediction_error", "sliding_variable", "tracking_error"});
  c.estimator_target =
      r.Enum<EstimatorTarget>("estimator_target", StringToEstimatorTarget, {"error_dynamics", "plant"});
  // The optional laws (absent: off; files written before them have neither key).
  if (r.Has("compensator_normalised")) c.compensator_normalised = r.Bool("compensator_normalised");
  if (r.Has("tracking_target")) {
    c.tracking_target = r.Enum<TrackingTarget>("tracking_target", StringToTrackingTarget, {"zero", "hold_manifold"});
  }
  c.gains = GainsFromJson(r.Get("gains"), source, c);
  r.RejectUnknown();

  const FlsModel model = ModelFromJson(model_json, source + ": model");
  for (size_t i = 0; i < model.inputs.size(); ++i) {
    ControllerSignal s;
    if (!StringToControllerSignal(model.inputs[i].name, &s)) {
      throw InputError::AtKey(source, "model.inputs[" + std::to_string(i) + "].name",
                              "'" + model.inputs[i].name +
                                  "' is not a controller signal (e1, e2, e3, z1, z2, z3, sigma1, sigma1_dot)");
    }
  }
  c.SetEstimatorModel(model);
  std::string why;
  if (!c.IsValid(&why)) throw InputError(source + ": controller: " + why);
  return c;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

class Differ {
 public:
  explicit Differ(std::string* out) : out_(out) {}
  bool ok() const { return ok_; }
  template <typename V>
  void Value(const std::string& key, const V& a, const V& b) {
    if (ok_ && !(a == b)) Fail(key, "differs");
  }
  void Number(const std::string& key, double a, double b) {
    if (ok_ && !SameBits(a, b)) Fail(key, FormatDouble(a) + " vs " + FormatDouble(b));
  }
  void Numbers(const std::string& key, const std::vector<double>& a, const std::vector<double>& b) {
    if (!ok_) return;
    if (a.size() != b.size()) return Fail(key, std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " entries");
    for (size_t i = 0; i < a.size(); ++i) Number(key + "[" + std::to_string(i) + "]", a[i], b[i]);
  }
  void Fail(const std::string& key, const std::string& what) {
    ok_ = false;
    if (out_ != nullptr) *out_ = key + ": " + what;
  }

 private:
  std::string* out_;
  bool ok_ = true;
};

void CompareModels(const FlsModel& a, const FlsModel& b, Differ* d) {
  d->Value("model.type", a.type, b.type);
  if (a.inputs.size() != b.inputs.size()) return d->Fail("model.inputs", "different number of inputs");
  for (size_t i = 0; i < a.inputs.size(); ++i) {
    const std::string key = "model.inputs[" + std::to_string(i) + "]";
    d->Value(key + ".name", a.inputs[i].name, b.inputs[i].name);
    d->Numbers(key + ".centres", a.inputs[i].centres, b.inputs[i].centres);
    d->Numbers(key + ".upper_widths", a.inputs[i].upper_widths, b.inputs[i].upper_widths);
    d->Numbers(key + ".lower_widths", a.inputs[i].lower_widths, b.inputs[i].lower_widths);
  }
  if (a.slices.size() != b.slices.size()) return d->Fail("model.slices", "different number of slices");
  for (size_t k = 0; k < a.slices.size(); ++k) {
    d->Number("model.slices[" + std::to_string(k) + "][0]", a.slices[k].lower_level, b.slices[k].lower_level);
    d->Number("model.slices[" + std::to_string(k) + "][1]", a.slices[k].upper_level, b.slices[k].upper_level);
  }
  d->Numbers("model.rules.upper", a.upper_rules, b.upper_rules);
  d->Numbers("model.rules.lower", a.lower_rules, b.lower_rules);
}

void CompareControllers(const ControllerConfig& a, const ControllerConfig& b, Differ* d) {
  d->Value("controller.preset", a.preset, b.preset);
  d->Number("controller.ts", a.ts, b.ts);
  d->Number("controller.u_max", a.u_max, b.u_max);
  d->Value("controller.parts.feedforward", a.parts.feedforward, b.parts.feedforward);
  d->Value("controller.parts.optimal", a.parts.optimal, b.parts.optimal);
  d->Value("controller.parts.compensator", a.parts.compensator, b.parts.compensator);
  d->Value("controller.parts.estimator", a.parts.estimator, b.parts.estimator);
  d->Value("controller.parts.adaptation", a.parts.adaptation, b.parts.adaptation);
  d->Value("controller.parts.saturation", a.parts.saturation, b.parts.saturation);
  d->Value("controller.optimal_inputs", a.optimal_inputs, b.optimal_inputs);
  d->Value("controller.compensator_channel", a.compensator_channel, b.compensator_channel);
  d->Value("controller.couple_u1", a.couple_u1, b.couple_u1);
  d->Value("controller.compensator_zeta", a.compensator_zeta, b.compensator_zeta);
  d->Value("controller.anti_windup", a.anti_windup, b.anti_windup);
  d->Value("controller.sigma_dot_source", a.sigma_dot_source, b.sigma_dot_source);
  d->Value("controller.adaptation_signal", a.adaptation_signal, b.adaptation_signal);
  d->Value("controller.estimator_target", a.estimator_target, b.estimator_target);
  d->Value("controller.compensator_normalised", a.compensator_normalised, b.compensator_normalised);
  d->Value("controller.tracking_target", a.tracking_target, b.tracking_target);
  for (const GainInfo& info : ControllerGainInfo()) {
    d->Number(std::string("controller.gains.") + info.name, a.gains[info.id], b.gains[info.id]);
  }
  CompareModels(EstimatorModelInUse(a.estimator), EstimatorModelInUse(b.estimator), d);
  d->Value("model.inputs (signals)", a.estimator.inputs, b.estimator.inputs);
}

}  // namespace

FlsModel EstimatorModelInUse(const EstimatorModel& e) {
  FlsModel m = e.model;
  const FlsLayout& layout = e.layout;
  const FlsFlatParameters& flat = e.flat;
  if (flat.centres.size() != static_cast<size_t>(layout.NumMfsTotal()) ||
      layout.NumInputs() != m.NumInputs()) {
    return m;  // an inconsistent estimator; ControllerConfig::IsValid reports it
  }
  for (int i = 0; i < m.NumInputs(); ++i) {
    FlsInput& in = m.inputs[static_cast<size_t>(i)];
    const auto from = static_cast<size_t>(layout.mf_offset[static_cast<size_t>(i)]);
    const auto to = static_cast<size_t>(layout.mf_offset[static_cast<size_t>(i) + 1]);
    in.centres.assign(flat.centres.begin() + from, flat.centres.begin() + to);
    in.upper_widths.assign(flat.upper_widths.begin() + from, flat.upper_widths.begin() + to);
    in.lower_widths.assign(flat.lower_widths.begin() + from, flat.lower_widths.begin() + to);
  }
  m.upper_rules = flat.upper_rules;
  m.lower_rules = flat.lower_rules;
  return m;
}

ParameterFile ParameterFileFromJson(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source + ": expected a JSON object (a t3tune parameter file)");
  auto format = j.find("format");
  if (format == j.end()) throw InputError::AtKey(source, "format", std::string("missing (expected \"") + kParameterFileFormat + "\")");
  if (!format->is_string() || format->get<std::string>() != kParameterFileFormat) {
    throw InputError::AtKey(source, "format",
                            std::string("expected \"") + kParameterFileFormat + "\", got " + ObjectReader::Brief(*format));
  }
  for (const char* key : {"provenance", "controller", "model"}) {
    if (!j.contains(key)) throw InputError::AtKey(source, key, "missing");
  }
  ParameterFile pf;
  pf.provenance = ProvenanceFromJson(j.at("provenance"), source);
  pf.controller = ControllerFromJson(j.at("controller"), j.at("model"), source);
  if (j.contains("scenario") && !j.at("scenario").is_null()) {
    if (!j.at("scenario").is_object()) throw InputError::AtKey(source, "scenario", "expected an object (a scenario)");
    ParseSimConfig(json{{"scenario", j.at("scenario")}}.dump(), source + ": scenario", "");  // its keys checked now
    pf.scenario = j.at("scenario");
  }
  return pf;
}

json ParameterFileToJson(const ParameterFile& pf) {
  json j;
  j["format"] = kParameterFileFormat;
  j["provenance"] = ProvenanceToJson(pf.provenance);
  j["controller"] = ControllerSettingsToJson(pf.controller);
  j["model"] = ModelToJson(EstimatorModelInUse(pf.controller.estimator));
  if (!pf.scenario.is_null()) j["scenario"] = pf.scenario;
  return j;
}

ParameterFile ReadParameterFile(const std::string& path) { return ParameterFileFromJson(ReadJsonFile(path), path); }

void WriteParameterFile(const std::string& path, const ParameterFile& pf) {
  // Write only what reads back identical: the same validation as loading, then an exact comparison.
  const json j = ParameterFileToJson(pf);
  ParameterFile back;
  try {
    back = ParameterFileFromJson(j, "parameter file");
  } catch (const InputError& e) {
    throw InputError(path + ": refusing to write: " + e.what());
  }
  std::string difference;
  if (!SameParameterFile(pf, back, &difference)) {
    throw InputError(path + ": refusing to write: would not read back identically (" + difference + ")");
  }
  WriteJsonFileAtomic(path, j);
}

ControllerConfig LoadParameterFile(const std::string& path) { return ReadParameterFile(path).controller; }

namespace {

// j[key] when it is a string, else "" (never throws for a wrong type).
std::string StringOr(const json& j, const char* key) {
  if (!j.is_object()) return "";
  auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

}  // namespace

ParameterFile ParameterFileFromTunedJson(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source + ": expected a JSON object (a t3tune tuned file)");
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string() || format->get<std::string>() != kTunedFileFormat) {
    throw InputError::AtKey(source, "format", std::string("expected \"") + kTunedFileFormat + "\", got " +
                            (format == j.end() ? std::string("nothing") : ObjectReader::Brief(*format)));
  }
  for (const char* key : {"controller", "provenance"}) {
    if (!j.contains(key) || !j.at(key).is_object()) throw InputError::AtKey(source, key, "missing (expected an object)");
  }
  json controller = j.at("controller");
  if (!controller.contains("estimator_model")) {
    throw InputError::AtKey(source, "controller.estimator_model", "missing");
  }
  const json model = controller.at("estimator_model");
  controller.erase("estimator_model");
  const json& tuned = j.at("provenance");
  json provenance = {{"tool_version", StringOr(tuned, "version")},
                     {"date", UtcTimestamp()},
                     {"spec", StringOr(tuned, "spec")},
                     {"seed", tuned.contains("seed") ? tuned.at("seed") : json(nullptr)},
                     {"cost", tuned.contains("best_cost") ? tuned.at("best_cost") : json(nullptr)},
                     {"source", "t3tune tune (" + StringOr(tuned, "algorithm") + ", config " +
                                    StringOr(tuned, "config") + "), converted from " + source}};
  json converted = {{"format", kParameterFileFormat},
                          {"provenance", provenance},
                          {"controller", controller},
                          {"model", model}};
  if (j.contains("scenario")) converted["scenario"] = j.at("scenario");  // what it was tuned on
  return ParameterFileFromJson(converted, source);
}

bool IsParameterFile(const json& j) { return StringOr(j, "format").rfind("t3tune-params/", 0) == 0; }

ParameterFile ParameterFileFromEitherJson(const json& j, const std::string& source) {
  // Any version of the tuned format goes to its reader, which names the version it expects.
  if (StringOr(j, "format").rfind("t3tune-tuned/", 0) == 0) return ParameterFileFromTunedJson(j, source);
  return ParameterFileFromJson(j, source);
}

ParameterFile ReadParameterOrTunedFile(const std::string& path) { return ParameterFileFromEitherJson(ReadJsonFile(path), path); }

bool SameControllerConfig(const ControllerConfig& a, const ControllerConfig& b, std::string* difference) {
  Differ d(difference);
  CompareControllers(a, b, &d);
  return d.ok();
}

bool SameParameterFile(const ParameterFile& a, const ParameterFile& b, std::string* difference) {
  Differ d(difference);
  d.Value("provenance.tool_version", a.provenance.tool_version, b.provenance.tool_version);
  d.Value("provenance.date", a.provenance.date, b.provenance.date);
  d.Value("provenance.spec", a.provenance.spec, b.provenance.spec);
  d.Value("provenance.seed", a.provenance.seed, b.provenance.seed);
  d.Value("provenance.source", a.provenance.source, b.provenance.source);
  d.Value("provenance.cost", a.provenance.cost.has_value(), b.provenance.cost.has_value());
  if (a.provenance.cost && b.provenance.cost) d.Number("provenance.cost", *a.provenance.cost, *b.provenance.cost);
  CompareControllers(a.controller, b.controller, &d);
  return d.ok();
}

std::string UtcTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace t3tune
