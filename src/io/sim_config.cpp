#include "t3tune/io/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_node.hpp"
#include "t3tune/core/quote.hpp"
#include "t3tune/dynamics/path_reference.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/io/scenario_registry.hpp"
#include "t3tune/io/yaml_node.hpp"
#include "yaml_document.hpp"

namespace t3tune {
namespace {

using Node = YamlNode;

// A noise block: `variance` per sample, or `intensity` (a power spectral density, independent of ts: the
// per-sample variance is intensity / ts, converted once ts is known; *intensity < 0 when not given).
void ReadNoise(const Node& n, double* variance, double* intensity, std::uint64_t* seed) {
  n.CheckKeys({"variance", "intensity", "seed"});
  if (n.node["variance"] && n.node["intensity"]) n.Fail("give variance or intensity, not both");
  ForKey(n, "variance", [&](const Node& c) { *variance = c.NonNegative(); });
  ForKey(n, "intensity", [&](const Node& c) { *intensity = c.NonNegative(); });
  ForKey(n, "seed", [&](const Node& c) { *seed = c.Seed(); });
}

void ReadScenario(const Node& n, const std::string& base_dir, Scenario* s) {
  n.CheckKeys({"initial_error", "initial_state", "initial_pose", "plant", "disturbance", "reference",
               "actuator_time_constant", "process_noise", "measurement_noise", "t_final", "ts", "dt", "integrator",
               "cvode", "divergence_bound"});
  int starts = 0;
  for (const char* key : {"initial_error", "initial_state", "initial_pose"}) starts += n.node[key] ? 1 : 0;
  if (starts > 1) n.Fail("give one of initial_error, initial_state, initial_pose");
  ScenarioContext context;
  context.base_dir = base_dir;
  ForKey(n, "disturbance", [&](const Node& c) {
    context.builtin_disturbance = c.Enum(&StringToDisturbance, DisturbanceNames());
    context.disturbance_given = true;
  });
  const ScenarioRegistry& registry = ScenarioRegistry::Instance();
  s->plant = CaseStudyPlant();
  if (context.disturbance_given) s->plant = std::make_shared<BuiltinPlant>(ChainedPlant{PlantFunction::kCaseStudy, context.builtin_disturbance});
  ForKey(n, "plant", [&](const Node& c) { s->plant = registry.MakePlant(c, context); });
  ForKey(n, "reference", [&](const Node& c) { s->reference = registry.MakeReference(c, context); });
  ForKey(n, "initial_error", [&](const Node& c) {
    const std::array<double, 3> e = c.Numbers<3>();
    s->initial_is_state = false;
    for (int i = 0; i < 3; ++i) s->initial_error[i] = e[i];
  });
  ForKey(n, "initial_state", [&](const Node& c) { s->SetInitialState(c.Numbers<3>()); });
  ForKey(n, "initial_pose", [&](const Node& c) {
    c.CheckKeys({"x", "y", "theta"});
    Pose pose;
    ForKey(c, "x", [&](const Node& v) { pose.x = v.Number(); });
    ForKey(c, "y", [&](const Node& v) { pose.y = v.Number(); });
    ForKey(c, "theta", [&](const Node& v) { pose.theta = v.Number(); });
    std::string why;
    if (!s->SetInitialPose(pose, &why)) c.Fail(why);
  });
  ForKey(n, "actuator_time_constant", [&](const Node& c) {
    const std::array<double, 2> tau = c.Numbers<2>();
    for (int i = 0; i < 2; ++i) {
      if (!(tau[i] >= 0.0)) c.Element(static_cast<size_t>(i)).Fail("must be >= 0 (0: no lag)");
      s->actuator_time_constant[i] = tau[i];
    }
  });
  double process_intensity = -1.0, measurement_intensity = -1.0;
  ForKey(n, "process_noise",
         [&](const Node& c) { ReadNoise(c, &s->process_noise_variance, &process_intensity, &s->process_seed); });
  ForKey(n, "measurement_noise",
         [&](const Node& c) {
           ReadNoise(c, &s->measurement_noise_variance, &measurement_intensity, &s->measurement_seed);
         });
  ForKey(n, "t_final", [&](const Node& c) { s->t_final = c.Positive(); });
  ForKey(n, "ts", [&](const Node& c) { s->ts = c.Positive(); });
  ForKey(n, "dt", [&](const Node& c) { s->dt = c.Positive(); });
  ForKey(n, "integrator", [&](const Node& c) { s->integrator = c.Enum(&StringToIntegrator, IntegratorNames()); });
  ForKey(n, "cvode", [&](const Node& c) {
    c.CheckKeys({"rtol", "atol"});
    ForKey(c, "rtol", [&](const Node& v) { s->cvode_rtol = v.Positive(); });
    ForKey(c, "atol", [&](const Node& v) { s->cvode_atol = v.Positive(); });
  });
  ForKey(n, "divergence_bound", [&](const Node& c) { s->divergence_bound = c.Positive(); });
  // Process noise is held over each ts and measurement noise averaged over it: both have variance q / ts.
  if (process_intensity >= 0.0) s->process_noise_variance = process_intensity / s->ts;
  if (measurement_intensity >= 0.0) s->measurement_noise_variance = measurement_intensity / s->ts;
  std::string why;
  if (!s->IsValid(&why)) n.Fail(why);
  // A path must stay away from its chart's singularity over the whole horizon (checked now, not mid-tuning).
  if (const auto* path = dynamic_cast<const PathReference*>(s->reference.get())) {
    const double t_bad = path->FindSingularity(s->t_final, std::min(s->ts, 1e-2));
    if (t_bad >= 0.0) {
      n.Child("reference").Fail(
          std::string("the path is singular in the ") + path->Chart().Name() + "-chart at t = " + FormatDouble(t_bad) +
          " s (ud1 = " + (&path->Chart() == &XChart() ? "x'" : "theta'") + " is about 0 there; use the other chart)");
    }
  }
}

void ReadController(const Node& n, const std::string& base_dir, const ControllerPreset* preset_override,
                    ControllerConfig* c) {
  n.CheckKeys({"preset", "parts", "optimal_inputs", "compensator_channel", "couple_u1", "compensator_zeta",
               "anti_windup", "sigma_dot_source", "adaptation_signal", "estimator_target", "estimator_type",
               "estimator_model", "u_max", "gains", "compensator_normalised", "tracking_target"});
  ControllerPreset preset = ControllerPreset::kDefault;
  ForKey(n, "preset", [&](const Node& v) { preset = v.Enum(&StringToControllerPreset, ControllerPresetNames()); });
  if (preset_override != nullptr) preset = *preset_override;
  *c = MakeControllerConfig(preset);
  ForKey(n, "parts", [&](const Node& p) {
    p.CheckKeys({"feedforward", "optimal", "compensator", "estimator", "adaptation", "saturation"});
    ForKey(p, "feedforward", [&](const Node& v) { c->parts.feedforward = v.Bool(); });
    ForKey(p, "optimal", [&](const Node& v) { c->parts.optimal = v.Bool(); });
    ForKey(p, "compensator", [&](const Node& v) { c->parts.compensator = v.Bool(); });
    ForKey(p, "estimator", [&](const Node& v) { c->parts.estimator = v.Bool(); });
    ForKey(p, "adaptation", [&](const Node& v) { c->parts.adaptation = v.Bool(); });
    ForKey(p, "saturation", [&](const Node& v) { c->parts.saturation = v.Bool(); });
  });
  ForKey(n, "optimal_inputs", [&](const Node& v) { c->optimal_inputs = v.Enum(&StringToOptimalInputs, OptimalInputsNames()); });
  ForKey(n, "compensator_channel",
         [&](const Node& v) { c->compensator_channel = v.Enum(&StringToCompensatorChannel, CompensatorChannelNames()); });
  ForKey(n, "couple_u1", [&](const Node& v) { c->couple_u1 = v.Bool(); });
  ForKey(n, "compensator_zeta", [&](const Node& v) { c->compensator_zeta = v.Bool(); });
  ForKey(n, "anti_windup", [&](const Node& v) { c->anti_windup = v.Bool(); });
  ForKey(n, "compensator_normalised", [&](const Node& v) { c->compensator_normalised = v.Bool(); });
  ForKey(n, "tracking_target",
         [&](const Node& v) { c->tracking_target = v.Enum(&StringToTrackingTarget, TrackingTargetNames()); });
  ForKey(n, "sigma_dot_source",
         [&](const Node& v) { c->sigma_dot_source = v.Enum(&StringToSigmaDotSource, SigmaDotSourceNames()); });
  ForKey(n, "adaptation_signal", [&](const Node& v) {
    c->adaptation_signal =
        v.Enum(&StringToAdaptationSignal, AdaptationSignalNames());
  });
  ForKey(n, "estimator_target",
         [&](const Node& v) { c->estimator_target = v.Enum(&StringToEstimatorTarget, EstimatorTargetNames()); });
  if (n.node["estimator_type"] && n.node["estimator_model"]) {
    n.Fail("give estimator_type or estimator_model, not both");
  }
  ForKey(n, "estimator_type", [&](const Node& v) {
    const FlsType type = v.Enum(&StringToFlsType, FlsTypeNames());
    c->SetEstimatorModel(DefaultEstimatorModel(type));
  });
  ForKey(n, "estimator_model", [&](const Node& v) {
    const FlsModel m = ReadModelFile(ResolveAgainst(base_dir, v.String()));
    try {
      c->SetEstimatorModel(m);
    } catch (const InputError& e) {
      v.Fail(e.what());
    }
  });
  ForKey(n, "u_max", [&](const Node& v) { c->u_max = v.Positive(); });
  ForKey(n, "gains", [&](const Node& g) {
    if (!g.node.IsMap()) g.Fail("expected a mapping of gain names to numbers");
    for (const auto& kv : g.node) {
      const std::string name = kv.first.as<std::string>();
      const Node v = g.Sub(kv.second, g.ChildPath(name));
      GainId id;
      if (!StringToGainId(name, &id)) v.Fail("unknown gain '" + name + "'");
      try {
        c->gains.Set(id, v.Number());
      } catch (const InputError& e) {
        v.Fail(e.what());
      }
    }
  });
}

}  // namespace

SimConfig DefaultSimConfig(ControllerPreset preset) {
  SimConfig c;
  c.controller = MakeControllerConfig(preset);
  c.controller.ts = c.scenario.ts;
  return c;
}

SimConfig ParseSimConfig(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                         const ControllerPreset* preset_override, bool name_lines) {
  const YAML::Node root = LoadYamlDocument(yaml_text, source);
  SimConfig c = DefaultSimConfig(preset_override != nullptr ? *preset_override : ControllerPreset::kDefault);
  if (root.IsNull()) return c;
  const Node top{root, "", source, name_lines};
  top.CheckKeys({"scenario", "controller"});
  ForKey(top, "scenario", [&](const Node& n) { ReadScenario(n, base_dir, &c.scenario); });
  ForKey(top, "controller", [&](const Node& n) { ReadController(n, base_dir, preset_override, &c.controller); });
  c.controller.ts = c.scenario.ts;
  std::string why;
  if (!c.controller.IsValid(&why)) throw InputError(source + ": controller: " + why);
  return c;
}

Scenario ParseScenarioBlock(const YamlNode& block, const std::string& base_dir) {
  Scenario s;
  ReadScenario(block, base_dir, &s);
  return s;
}

SimConfig ReadSimConfig(const std::string& path, const ControllerPreset* preset_override) {
  const std::string text = ReadFileToString(path);
  const size_t slash = path.find_last_of('/');
  return ParseSimConfig(text, path, slash == std::string::npos ? "" : path.substr(0, slash), preset_override);
}

void ApplyGainsJson(const nlohmann::json& j, const std::string& source, ControllerGains* gains) {
  const JsonNode g = JsonNode(j, "", source).Get("gains");
  if (!g.value().is_object()) g.Fail("expected an object of name: number");
  for (auto it = g.value().begin(); it != g.value().end(); ++it) {
    GainId id;
    if (!StringToGainId(it.key(), &id)) g.FailKey(it.key(), "unknown gain " + QuoteForMessage(it.key()));
    const JsonNode value = g.Get(it.key());
    const double v = value.Number();
    try {
      gains->Set(id, v);
    } catch (const InputError& e) {
      value.Fail(e.what());
    }
  }
}

nlohmann::json ScenarioToJson(const Scenario& s) {
  // A built-in plant is written as its two names (the format before plants had kinds, so a case-study
  // result keeps its bytes); every other plant as its block.
  nlohmann::json plant = s.plant->Describe(), disturbance;
  if (dynamic_cast<const BuiltinPlant*>(s.plant.get()) != nullptr) {
    disturbance = plant.at("disturbance");
    plant = plant.at("kind");
  }
  nlohmann::json j = {
          {"plant", plant},
          {"process_noise", {{"variance", s.process_noise_variance}, {"seed", s.process_seed}}},
          {"measurement_noise", {{"variance", s.measurement_noise_variance}, {"seed", s.measurement_seed}}},
          {"t_final", s.t_final},
          {"ts", s.ts},
          {"dt", s.dt},
          {"integrator", IntegratorToString(s.integrator)},
          {"cvode", {{"rtol", s.cvode_rtol}, {"atol", s.cvode_atol}}},
          {"divergence_bound", s.divergence_bound}};
  if (!disturbance.is_null()) j["disturbance"] = disturbance;
  if (s.initial_is_state) {
    j["initial_state"] = {s.initial_state[0], s.initial_state[1], s.initial_state[2]};
  } else {
    j["initial_error"] = {s.initial_error[0], s.initial_error[1], s.initial_error[2]};
  }
  if (s.reference != CaseStudyReferencePtr()) j["reference"] = s.reference->Describe();
  if (s.HasActuatorLag()) j["actuator_time_constant"] = {s.actuator_time_constant[0], s.actuator_time_constant[1]};
  return j;
}

nlohmann::json ControllerSettingsToJson(const ControllerConfig& c) {
  nlohmann::json gains = nlohmann::json::object();
  for (const GainInfo& info : ControllerGainInfo()) {
    if (GainInUse(c, info.id)) gains[info.name] = c.gains[info.id];
  }
  nlohmann::json j = {{"preset", ControllerPresetToString(c.preset)},
          {"parts",
           {{"feedforward", c.parts.feedforward},
            {"optimal", c.parts.optimal},
            {"compensator", c.parts.compensator},
            {"estimator", c.parts.estimator},
            {"adaptation", c.parts.adaptation},
            {"saturation", c.parts.saturation}}},
          {"optimal_inputs", OptimalInputsToString(c.optimal_inputs)},
          {"compensator_channel", CompensatorChannelToString(c.compensator_channel)},
          {"couple_u1", c.couple_u1},
          {"compensator_zeta", c.compensator_zeta},
          {"anti_windup", c.anti_windup},
          {"sigma_dot_source", SigmaDotSourceToString(c.sigma_dot_source)},
          {"adaptation_signal", AdaptationSignalToString(c.adaptation_signal)},
          {"estimator_target", EstimatorTargetToString(c.estimator_target)},
          {"u_max", c.u_max},
          {"ts", c.ts},
          {"gains", gains}};
  // The optional laws are written only when on (files from before them stay fixed points).
  if (c.compensator_normalised) j["compensator_normalised"] = true;
  if (c.tracking_target != TrackingTarget::kZero) j["tracking_target"] = TrackingTargetToString(c.tracking_target);
  return j;
}

nlohmann::json ControllerConfigToJson(const ControllerConfig& c) {
  nlohmann::json j = ControllerSettingsToJson(c);
  j["estimator_model"] = ModelToJson(c.estimator.model);
  return j;
}

}  // namespace t3tune
