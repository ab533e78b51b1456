#include "t3tune/deploy/parameter_file.hpp"

#include <cmath>
#include <cstring>
#include <ctime>
#include <set>
#include <sstream>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/core/json_node.hpp"
#include "t3tune/core/quote.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/io/sim_config.hpp"

namespace t3tune {
namespace {

using nlohmann::json;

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

ParameterProvenance ProvenanceFromJson(const JsonNode& n) {
  ParameterProvenance p;
  p.tool_version = n.Get("tool_version").String();
  p.date = n.Get("date").String();
  p.spec = n.Get("spec").String();
  p.source = n.Get("source").String();
  const JsonNode seed = n.Get("seed");
  if (seed.value().is_number_unsigned()) {
    p.seed = seed.value().get<std::uint64_t>();
  } else if (!seed.value().is_null()) {
    seed.Fail("expected a non-negative integer or null, got " + JsonNode::Brief(seed.value()));
  }
  const JsonNode cost = n.Get("cost");
  if (!cost.value().is_null()) p.cost = cost.Number();
  return p;  // extra provenance keys are allowed: it is information, not configuration
}

std::string KnownGainNames() {
  std::string s;
  for (const GainInfo& info : ControllerGainInfo()) s += std::string(s.empty() ? "" : ", ") + info.name;
  return s;
}

// Every gain present, none unknown, each in range (or equal to the preset's literal value: presets such as
// `paper` keep their numbers exactly, see ControllerGains::SetUnchecked).
ControllerGains GainsFromJson(const JsonNode& n, const ControllerConfig& config) {
  const ControllerGains& preset_gains = config.gains;
  std::set<std::string> known;
  for (const GainInfo& info : ControllerGainInfo()) known.insert(info.name);
  if (!n.value().is_object()) n.Fail("expected a JSON object, got " + JsonNode::Brief(n.value()));
  for (auto it = n.value().begin(); it != n.value().end(); ++it) {
    if (known.count(it.key()) == 0) n.FailKey(it.key(), "unknown gain (known: " + KnownGainNames() + ")");
  }
  ControllerGains g = preset_gains;
  for (const GainInfo& info : ControllerGainInfo()) {
    if (!n.Has(info.name) && !GainInUse(config, info.id)) continue;  // an optional law's gain, law off
    if (!n.Has(info.name)) n.FailKey(info.name, "missing gain (a parameter file lists every gain in use)");
    const JsonNode value = n.Get(info.name);
    const double v = value.Number();
    const bool in_range = v >= info.lower && v <= info.upper;
    if (!in_range && v != preset_gains[info.id]) {
      value.Fail(FormatDouble(v) + " out of range [" + FormatDouble(info.lower) + ", " + FormatDouble(info.upper) + "]");
    }
    g.SetUnchecked(info.id, v);
  }
  return g;
}

ControllerParts PartsFromJson(const JsonNode& n) {
  n.CheckKeys({"feedforward", "optimal", "compensator", "estimator", "adaptation", "saturation"});
  ControllerParts p;
  p.feedforward = n.Get("feedforward").Bool();
  p.optimal = n.Get("optimal").Bool();
  p.compensator = n.Get("compensator").Bool();
  p.estimator = n.Get("estimator").Bool();
  p.adaptation = n.Get("adaptation").Bool();
  p.saturation = n.Get("saturation").Bool();
  return p;
}

ControllerConfig ControllerFromJson(const JsonNode& n, const json& model_json, const std::string& source) {
  n.CheckKeys({"preset", "ts", "u_max", "parts", "optimal_inputs", "compensator_channel", "couple_u1",
               "compensator_zeta", "anti_windup", "sigma_dot_source", "adaptation_signal", "estimator_target",
               "compensator_normalised", "tracking_target", "gains"});
  const ControllerPreset preset = n.Get("preset").Enum(&StringToControllerPreset, ControllerPresetNames());
  ControllerConfig c = MakeControllerConfig(preset);
  c.ts = n.Get("ts").Positive();
  c.u_max = n.Get("u_max").Positive();
  c.parts = PartsFromJson(n.Get("parts"));
  c.optimal_inputs = n.Get("optimal_inputs").Enum(&StringToOptimalInputs, OptimalInputsNames());
  c.compensator_channel = n.Get("compensator_channel").Enum(&StringToCompensatorChannel, CompensatorChannelNames());
  c.couple_u1 = n.Get("couple_u1").Bool();
  c.compensator_zeta = n.Get("compensator_zeta").Bool();
  c.anti_windup = n.Get("anti_windup").Bool();
  c.sigma_dot_source = n.Get("sigma_dot_source").Enum(&StringToSigmaDotSource, SigmaDotSourceNames());
  c.adaptation_signal = n.Get("adaptation_signal").Enum(&StringToAdaptationSignal, AdaptationSignalNames());
  c.estimator_target = n.Get("estimator_target").Enum(&StringToEstimatorTarget, EstimatorTargetNames());
  // The optional laws (absent: off; files written before them have neither key).
  if (n.Has("compensator_normalised")) c.compensator_normalised = n.Get("compensator_normalised").Bool();
  if (n.Has("tracking_target")) c.tracking_target = n.Get("tracking_target").Enum(&StringToTrackingTarget, TrackingTargetNames());
  c.gains = GainsFromJson(n.Get("gains"), c);

  const FlsModel model = ModelFromJson(model_json, source + ": model");
  for (size_t i = 0; i < model.inputs.size(); ++i) {
    ControllerSignal s;
    if (!StringToControllerSignal(model.inputs[i].name, &s)) {
      throw InputError::AtKey(source, "model.inputs[" + std::to_string(i) + "].name",
                              QuoteForMessage(model.inputs[i].name) + " is not a controller signal (" +
                                  ControllerSignalNames() + ")");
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
  const JsonNode top(j, "", source);
  top.CheckFormat({kParameterFileFormat});
  ParameterFile pf;
  pf.provenance = ProvenanceFromJson(top.Get("provenance"));
  pf.controller = ControllerFromJson(top.Get("controller"), top.Get("model").value(), source);
  if (top.Has("scenario") && !j.at("scenario").is_null()) {
    const JsonNode scenario = top.Get("scenario");
    if (!scenario.value().is_object()) scenario.Fail("expected an object (a scenario)");
    ParseSimConfig(json{{"scenario", scenario.value()}}.dump(), source + ": scenario", "", nullptr,
                   /*name_lines=*/false);  // its keys checked now
    pf.scenario = scenario.value();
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
  const JsonNode top(j, "", source);
  top.CheckFormat({kTunedFileFormat});
  for (const char* key : {"controller", "provenance"}) {
    if (!top.Get(key).value().is_object()) top.Get(key).Fail("expected an object");
  }
  json controller = j.at("controller");
  const json model = top.Get("controller").Get("estimator_model").value();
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
