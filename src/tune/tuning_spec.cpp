#include "t3tune/tune/tuning_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/quote.hpp"
#include "t3tune/tune/scenario_sampling.hpp"
#include "t3tune/tune/variable_scaling.hpp"
#include "t3tune/io/yaml_node.hpp"
#include "t3tune/tune/tune_limits.hpp"
#include "../io/yaml_document.hpp"

namespace t3tune {
namespace {

using SpecNode = YamlNode;


std::string JoinPath(const std::string& dir, const std::string& path) {
  if (path.empty() || path[0] == '/' || dir.empty()) return path;
  return dir + "/" + path;
}

// Key-by-key merge: maps merge recursively, anything else in `over` replaces `base`.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over.IsDefined() || over.IsNull()) return YAML::Clone(base);
  if (!(base.IsDefined() && base.IsMap() && over.IsMap())) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string k = kv.first.as<std::string>();
    const YAML::Node& b = base;
    out[k] = Merge(b[k], kv.second);
  }
  return out;
}

std::string GainNames() {
  std::string s;
  for (const GainInfo& g : ControllerGainInfo()) s += (s.empty() ? "" : ", ") + std::string(g.name);
  return s;
}

TunedGain ReadVariable(const SpecNode& n, const ControllerGains& base_gains) {
  const SpecNode name_node = n.node.IsScalar() ? n : n.Child("name");
  if (!n.node.IsScalar()) {
    n.CheckKeys({"name", "lower", "upper", "initial", "log_scale"});
    if (!n.Has("name")) n.Fail("missing 'name'");
  }
  const std::string name = name_node.String();
  GainId id;
  if (!StringToGainId(name, &id)) name_node.Fail("unknown gain '" + name + "' (gains: " + GainNames() + ")");
  const GainInfo& info = ControllerGainInfo(id);
  TunedGain g{id, {name, info.lower, info.upper, base_gains[id], info.log_scale}};
  TuningVariable& v = g.variable;
  if (!n.node.IsScalar()) {
    const auto in_range = [&](const SpecNode& c) {
      const double x = c.Number();
      if (x < info.lower || x > info.upper) {
        c.Fail(FormatDouble(x) + " outside the range of gain '" + name + "' [" + FormatDouble(info.lower) + ", " +
               FormatDouble(info.upper) + "]");
      }
      return x;
    };
    if (n.Has("lower")) v.lower = in_range(n.Child("lower"));
    if (n.Has("upper")) v.upper = in_range(n.Child("upper"));
    if (!(v.lower < v.upper)) {
      n.Fail("lower = " + FormatDouble(v.lower) + " >= upper = " + FormatDouble(v.upper) + " for gain '" + name + "'");
    }
    if (n.Has("log_scale")) v.log_scale = n.Child("log_scale").Bool();
    if (n.Has("initial")) {
      v.initial = in_range(n.Child("initial"));
    } else if (v.initial < v.lower || v.initial > v.upper) {
      n.Fail("the config's value " + FormatDouble(v.initial) + " of '" + name + "' is outside [" +
             FormatDouble(v.lower) + ", " + FormatDouble(v.upper) + "]; give 'initial'");
    }
  }
  std::string why;
  if (!IsValidVariable(v, &why)) n.Fail(why);
  return g;
}

void ReadObjective(const SpecNode& n, CostWeights* w) {
  n.CheckKeys({"w_rmse", "w_energy", "penalties"});
  if (n.Has("w_rmse")) w->w_rmse = n.Child("w_rmse").NonNegative();
  if (n.Has("w_energy")) w->w_energy = n.Child("w_energy").NonNegative();
  if (n.Has("penalties")) {
    const SpecNode p = n.Child("penalties");
    p.CheckKeys({"saturation", "total_variation", "estimation", "diverged"});
    if (p.Has("saturation")) w->w_saturation = p.Child("saturation").NonNegative();
    if (p.Has("total_variation")) w->w_total_variation = p.Child("total_variation").NonNegative();
    if (p.Has("estimation")) w->w_estimation = p.Child("estimation").NonNegative();
    if (p.Has("diverged")) {
      const SpecNode d = p.Child("diverged");
      w->max_finite_cost = d.Number();
      if (!(w->max_finite_cost > 0.0)) d.Fail("must be > 0");
    }
  }
  if (w->w_rmse == 0.0 && w->w_energy == 0.0 && w->w_saturation == 0.0 && w->w_total_variation == 0.0 &&
      w->w_estimation == 0.0) {
    n.Fail("every weight is 0: the objective would be constant");
  }
}

// One member: the merged scenario node parsed by the simulation config reader (one definition of the keys).
Scenario ParseMember(const YAML::Node& merged, const std::string& source) {
  return ParseScenarioBlock(YamlNode{merged, "scenario", source, /*with_lines=*/false}, "");
}

// scenarios.generate: `count` members whose keys are drawn from distributions (docs/tuning.md, "Generated
// ensembles"). Each key is a scenario key or a dotted path into one (measurement_noise.variance).
struct SampledKey {
  std::vector<std::string> path;
  SpecNode where;
  enum Kind { kUniform, kNormal, kInteger, kChoice } kind;
  bool vector = false;                          // a list of ranges: a list value
  std::vector<std::pair<double, double>> ranges;  // (lower, upper) or (mean, stddev)
  bool clip = false;
  double clip_lo = 0.0, clip_hi = 0.0;
  YAML::Node choices;
};

std::pair<double, double> ReadPair(const SpecNode& n, bool is_normal) {
  if (!n.node.IsSequence() || n.node.size() != 2) {
    n.Fail(is_normal ? "expected [mean, stddev]" : "expected [lower, upper]");
  }
  const double a = n.Element(0).Number(), b = n.Element(1).Number();
  if (is_normal && !(b >= 0.0)) n.Element(1).Fail("stddev " + FormatDouble(b) + " < 0");
  if (!is_normal && !(a <= b)) n.Fail("lower " + FormatDouble(a) + " > upper " + FormatDouble(b));
  return {a, b};
}

SampledKey ReadSampledKey(const SpecNode& n, const std::string& name) {
  static const char* kForms = "expected a distribution: {uniform: [lo, hi]}, {normal: [mean, stddev]} (optional "
                              "clip: [lo, hi]), {integer: [lo, hi]} or {choice: [values...]}";
  SampledKey k{{}, n, SampledKey::kUniform, false, {}, false, 0.0, 0.0, YAML::Node()};
  for (size_t start = 0;;) {
    const size_t dot = name.find('.', start);
    k.path.push_back(name.substr(start, dot - start));
    if (k.path.back().empty()) n.Fail("empty key in the dotted path '" + name + "'");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!n.node.IsMap()) n.Fail(kForms);
  n.CheckKeys({"uniform", "normal", "integer", "choice", "clip"});
  const int forms = n.Has("uniform") + n.Has("normal") + n.Has("integer") + n.Has("choice");
  if (forms != 1) n.Fail(kForms);
  if (n.Has("choice")) {
    const SpecNode c = n.Child("choice");
    if (!c.node.IsSequence() || c.node.size() == 0) c.Fail("expected a non-empty list of values");
    k.kind = SampledKey::kChoice;
    k.choices = c.node;
  } else if (n.Has("integer")) {
    k.kind = SampledKey::kInteger;
    const SpecNode r = n.Child("integer");
    k.ranges.push_back(ReadPair(r, false));
    for (double v : {k.ranges[0].first, k.ranges[0].second}) {
      if (v != std::floor(v) || std::fabs(v) > 9007199254740991.0) r.Fail("expected integer bounds");
    }
  } else {
    const bool normal = n.Has("normal");
    k.kind = normal ? SampledKey::kNormal : SampledKey::kUniform;
    const SpecNode r = n.Child(normal ? "normal" : "uniform");
    if (r.node.IsSequence() && r.node.size() > 0 && r.node[0].IsSequence()) {
      k.vector = true;
      for (size_t i = 0; i < r.node.size(); ++i) k.ranges.push_back(ReadPair(r.Element(i), normal));
    } else {
      k.ranges.push_back(ReadPair(r, normal));
    }
  }
  if (n.Has("clip")) {
    if (k.kind != SampledKey::kNormal) n.Child("clip").Fail("only meaningful with normal");
    const std::pair<double, double> c = ReadPair(n.Child("clip"), false);
    k.clip = true;
    k.clip_lo = c.first;
    k.clip_hi = c.second;
  }
  return k;
}

YAML::Node Draw(const SampledKey& k, std::uint64_t* state) {
  const auto one = [&](const std::pair<double, double>& r) {
    if (k.kind == SampledKey::kUniform) return SampleUniform(state, r.first, r.second);
    const double v = SampleNormal(state, r.first, r.second);
    return k.clip ? std::min(std::max(v, k.clip_lo), k.clip_hi) : v;
  };
  switch (k.kind) {
    case SampledKey::kChoice:
      return YAML::Clone(k.choices[static_cast<size_t>(SampleIndex(state, k.choices.size()))]);
    case SampledKey::kInteger: {
      const auto lo = static_cast<long long>(k.ranges[0].first), hi = static_cast<long long>(k.ranges[0].second);
      return YAML::Node(lo + static_cast<long long>(SampleIndex(state, static_cast<std::uint64_t>(hi - lo) + 1)));
    }
    default: break;
  }
  if (!k.vector) return YAML::Node(one(k.ranges[0]));
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& r : k.ranges) list.push_back(one(r));
  return list;
}

void GenerateMembers(const SpecNode& g, const YAML::Node& base,
                     std::vector<std::pair<std::string, YAML::Node>>* members) {
  if (!g.node.IsMap()) g.Fail("expected a mapping: count, seed and scenario keys with distributions");
  if (!g.Has("count")) g.Fail("missing 'count'");
  const long count = g.Child("count").Integer(1, 10000000);
  const std::uint64_t seed =
      g.Has("seed") ? static_cast<std::uint64_t>(g.Child("seed").Integer(0, 9007199254740991L)) : 1;
  std::vector<SampledKey> keys;
  for (const auto& kv : g.node) {
    const std::string name = kv.first.as<std::string>();
    if (name == "count" || name == "seed") continue;
    keys.push_back(ReadSampledKey(g.Sub(kv.second, g.path + "." + name), name));
  }
  if (keys.empty()) g.Fail("no scenario key to sample (e.g. initial_error: {uniform: [[-1, 1], [-1, 1], [-1, 1]]})");
  for (long m = 0; m < count; ++m) {
    std::uint64_t state = MemberSampleState(seed, static_cast<std::uint64_t>(m));
    YAML::Node over(YAML::NodeType::Map);
    for (const SampledKey& k : keys) {
      YAML::Node value = Draw(k, &state);  // drawn in the spec's key order
      for (size_t i = k.path.size(); i-- > 1;) {
        YAML::Node wrap(YAML::NodeType::Map);
        wrap[k.path[i]] = value;
        value = wrap;
      }
      over = Merge(over, [&] {
        YAML::Node top(YAML::NodeType::Map);
        top[k.path[0]] = value;
        return top;
      }());
    }
    members->emplace_back(g.Where() + ": " + g.path + " (member " + std::to_string(m) + ")", Merge(base, over));
  }
}

void ReadScenarios(const SpecNode& n, const YAML::Node& config_scenario, const ControllerConfig& controller,
                   std::vector<SpecScenario>* out) {
  n.CheckKeys({"base", "vary", "generate", "list"});
  // yaml-cpp nodes are handles (assignment rebinds shared data), so every merge builds a new node.
  const YAML::Node from_config = Merge(YAML::Node(YAML::NodeType::Map), config_scenario);
  if (n.Has("base") && !n.Child("base").node.IsMap()) n.Child("base").Fail("expected a mapping of scenario keys");
  const YAML::Node base = n.Has("base") ? Merge(from_config, n.Child("base").node) : from_config;
  std::vector<std::pair<std::string, YAML::Node>> members;  // (source for messages, merged node)
  if (n.Has("vary")) {
    const SpecNode v = n.Child("vary");
    if (!v.node.IsMap() || v.node.size() == 0) v.Fail("expected a mapping of scenario keys to lists");
    std::vector<std::pair<std::string, YAML::Node>> axes;
    for (const auto& kv : v.node) {
      const std::string k = kv.first.as<std::string>();
      const SpecNode axis = v.Sub(kv.second, v.path + "." + k);
      if (!kv.second.IsSequence() || kv.second.size() == 0) axis.Fail("expected a non-empty list of values");
      axes.emplace_back(k, kv.second);
    }
    size_t count = 1;
    for (const auto& a : axes) count *= a.second.size();
    for (size_t m = 0; m < count; ++m) {
      YAML::Node over(YAML::NodeType::Map);
      std::string what;
      size_t rest = m;
      // First key slowest: peel indices from the last axis.
      std::vector<size_t> idx(axes.size());
      for (size_t a = axes.size(); a-- > 0;) {
        idx[a] = rest % axes[a].second.size();
        rest /= axes[a].second.size();
      }
      for (size_t a = 0; a < axes.size(); ++a) {
        over[axes[a].first] = axes[a].second[idx[a]];
        what += (what.empty() ? "" : ", ") + axes[a].first + "[" + std::to_string(idx[a]) + "]";
      }
      members.emplace_back(v.Where() + ": " + v.path + " (" + what + ")", Merge(base, over));
    }
  }
  if (n.Has("generate")) GenerateMembers(n.Child("generate"), base, &members);
  std::vector<std::string> names;
  for (size_t m = 0; m < members.size(); ++m) names.push_back("s" + std::to_string(m));
  if (n.Has("list")) {
    const SpecNode l = n.Child("list");
    if (!l.node.IsSequence()) l.Fail("expected a list of scenarios");
    for (size_t i = 0; i < l.node.size(); ++i) {
      const SpecNode e = l.Element(i);
      if (!e.node.IsMap()) e.Fail("expected a mapping of scenario keys");
      YAML::Node over = YAML::Clone(e.node);
      std::string name = "s" + std::to_string(members.size());
      if (e.Has("name")) {
        name = e.Child("name").String();
        if (name.empty()) e.Child("name").Fail("empty name");
        // It names a column of history.csv (cost_NAME).
        const std::string problem = CsvColumnNameProblem("cost_" + name);
        if (!problem.empty()) e.Child("name").Fail("scenario name " + QuoteForMessage(name) + " " + problem);
        over.remove("name");
      }
      members.emplace_back(e.Where() + ": " + e.path, Merge(base, over));
      names.push_back(name);
    }
  }
  if (members.empty()) n.Fail("the ensemble is empty (give scenarios.vary, scenarios.generate and/or scenarios.list)");
  std::set<std::string> seen;
  for (size_t m = 0; m < members.size(); ++m) {
    if (!seen.insert(names[m]).second) n.Fail("two members are named '" + names[m] + "'");
    SpecScenario s;
    s.name = names[m];
    s.config.scenario = ParseMember(members[m].second, members[m].first);
    s.config.controller = controller;
    s.config.controller.ts = s.config.scenario.ts;
    std::string why;
    if (!s.config.controller.IsValid(&why)) throw InputError(members[m].first + ": controller: " + why);
    out->push_back(std::move(s));
  }
}

void ReadBudget(const SpecNode& n, TuneOptions* o) {
  n.CheckKeys({"max_evaluations", "max_wall_seconds"});
  if (n.Has("max_evaluations")) o->max_evaluations = static_cast<int>(n.Child("max_evaluations").Integer(1, 100000000));
  if (n.Has("max_wall_seconds")) o->max_wall_seconds = n.Child("max_wall_seconds").NonNegative();
}

TuningSpec ParseSpec(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                     const std::string& config_override, bool for_validation, bool name_lines) {
  const YAML::Node root = LoadYamlDocument(yaml_text, source);
  TuningSpec spec;
  spec.path = source;
  const SpecNode top{root, "", spec.path, name_lines};
  if (!root.IsMap()) throw InputError(source + ": expected a mapping with at least 'variables' and 'scenarios'");
  top.CheckKeys({"description", "config", "variables", "objective", "scenarios", "aggregate", "quantile",
                 "algorithm", "starts", "seed", "budget", "initial_step", "checkpoint_interval_seconds"});
  if (top.Has("description")) spec.description = top.Child("description").String();

  // The base config: controller and the scenario every member starts from.
  YAML::Node config_scenario;
  SimConfig base = DefaultSimConfig(ControllerPreset::kDefault);
  if (!config_override.empty()) {
    spec.config_path = config_override;
  } else if (top.Has("config")) {
    spec.config_path = JoinPath(base_dir, top.Child("config").String());
  }
  if (!spec.config_path.empty()) {
    base = ReadSimConfig(spec.config_path);  // its own messages name the config file
    const YAML::Node doc = LoadYamlDocument(ReadFileToString(spec.config_path), spec.config_path);
    if (doc.IsMap() && doc["scenario"]) config_scenario = doc["scenario"];
  }

  // A validation spec may be a tuning spec: its variables are then checked, not used.
  if (!top.Has("variables") && !for_validation) top.Fail("missing 'variables'");
  const SpecNode vars = top.Child("variables");
  if (top.Has("variables") && (!vars.node.IsSequence() || vars.node.size() == 0)) {
    vars.Fail("expected a non-empty list of gains");
  }
  std::set<std::string> names;
  for (size_t i = 0; top.Has("variables") && i < vars.node.size(); ++i) {
    const TunedGain g = ReadVariable(vars.Element(i), base.controller.gains);
    if (!names.insert(g.variable.name).second) vars.Element(i).Fail("gain '" + g.variable.name + "' listed twice");
    spec.variables.push_back(g);
  }

  if (top.Has("objective")) ReadObjective(top.Child("objective"), &spec.weights);
  if (!top.Has("scenarios")) top.Fail("missing 'scenarios'");
  ReadScenarios(top.Child("scenarios"), config_scenario, base.controller, &spec.scenarios);

  TuneOptions& o = spec.options;
  if (top.Has("aggregate")) {
    const SpecNode a = top.Child("aggregate");
    if (!StringToTuneAggregate(a.String(), &o.aggregate)) a.Fail("'" + a.String() + "' is not one of mean, quantile");
  }
  if (top.Has("quantile")) {
    const SpecNode q = top.Child("quantile");
    if (o.aggregate != TuneAggregate::kQuantile) q.Fail("only meaningful with aggregate: quantile");
    o.quantile = q.Number();
    if (!(o.quantile >= 0.0 && o.quantile <= 1.0)) q.Fail(FormatDouble(o.quantile) + " out of range [0, 1]");
  }
  if (top.Has("algorithm")) {
    const SpecNode a = top.Child("algorithm");
    if (!StringToTuneAlgorithm(a.String(), &o.algorithm)) {
      a.Fail("unknown algorithm '" + a.String() + "' (expected one of " + TuneAlgorithmNames() + ")");
    }
  }
  if (top.Has("starts")) o.num_starts = static_cast<int>(top.Child("starts").Integer(1, kMaxTuneStarts));
  if (top.Has("seed")) o.seed = static_cast<std::uint64_t>(top.Child("seed").Integer(0, 9007199254740991L));
  if (top.Has("budget")) ReadBudget(top.Child("budget"), &o);
  if (top.Has("initial_step")) {
    const SpecNode s = top.Child("initial_step");
    o.initial_step = s.Number();
    if (!(o.initial_step > 0.0 && o.initial_step <= 0.5)) s.Fail(FormatDouble(o.initial_step) + " outside (0, 0.5]");
  }
  if (top.Has("checkpoint_interval_seconds")) {
    o.checkpoint_interval_seconds = top.Child("checkpoint_interval_seconds").NonNegative();
  }
  o.divergence_penalty = spec.weights.max_finite_cost;
  std::string why;
  if (!o.IsValid(&why)) throw InputError(source + ": " + why);
  return spec;
}

}  // namespace

TuningSpec ParseTuningSpec(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                           const std::string& config_override, bool name_lines) {
  return ParseSpec(yaml_text, source, base_dir, config_override, false, name_lines);
}

TuningSpec ParseValidationSpec(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                               const std::string& config_override, bool name_lines) {
  TuningSpec spec = ParseSpec(yaml_text, source, base_dir, config_override, true, name_lines);
  spec.variables.clear();
  return spec;
}

TuningSpec ReadTuningSpec(const std::string& path, const std::string& config_override) {
  const std::string text = ReadFileToString(path);
  const size_t slash = path.find_last_of('/');
  return ParseTuningSpec(text, path, slash == std::string::npos ? "" : path.substr(0, slash), config_override);
}

TuningSpec ReadValidationSpec(const std::string& path, const std::string& config_override) {
  const std::string text = ReadFileToString(path);
  const size_t slash = path.find_last_of('/');
  return ParseValidationSpec(text, path, slash == std::string::npos ? "" : path.substr(0, slash), config_override);
}

nlohmann::json TuningSpecToJson(const TuningSpec& spec) {
  nlohmann::json vars = nlohmann::json::array();
  for (const TunedGain& g : spec.variables) {
    const TuningVariable& v = g.variable;
    vars.push_back({{"name", v.name}, {"lower", v.lower}, {"upper", v.upper}, {"initial", v.initial},
                    {"log_scale", v.log_scale}});
  }
  nlohmann::json members = nlohmann::json::array();
  for (const SpecScenario& s : spec.scenarios) {
    members.push_back({{"name", s.name}, {"scenario", ScenarioToJson(s.config.scenario)}});
  }
  const CostWeights& w = spec.weights;
  return {{"description", spec.description},
          {"config", spec.config_path},
          {"variables", vars},
          {"objective",
           {{"w_rmse", w.w_rmse},
            {"w_energy", w.w_energy},
            {"penalties",
             {{"saturation", w.w_saturation},
              {"total_variation", w.w_total_variation},
              {"estimation", w.w_estimation},
              {"diverged", w.max_finite_cost}}}}},
          {"scenarios", members},
          {"controller", spec.scenarios.empty() ? nlohmann::json(nullptr)
                                                : ControllerConfigToJson(spec.scenarios[0].config.controller)}};
}

}  // namespace t3tune
