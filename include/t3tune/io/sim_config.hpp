// The simulation config file (YAML) of `simulate` and `replay`: a scenario and a controller.
// Every key is optional; absent keys keep the case study and the chosen preset. Unknown keys, wrong types
// and out-of-range values are InputError("FILE: controller.gains.eta: ...") (exit status 2).
//
//   scenario:
//     initial_error: [1, 0, 1]
//     plant: case_study            # case_study | mild | zero        (F)
//     disturbance: case_study      # case_study | zero               (d)
//     process_noise: {variance: 0.0, seed: 1}
//     measurement_noise: {variance: 0.0, seed: 2}
//     t_final: 10.0
//     ts: 0.001                    # control period = output grid
//     dt: 0.001                    # RK4 step (ts must be a multiple)
//     integrator: rk4              # rk4 | cvode
//     cvode: {rtol: 1.0e-10, atol: 1.0e-12}
//     divergence_bound: 1.0e4
//   controller:
//     preset: default              # default | paper  (applied first; the keys below override it)
//     parts: {feedforward: true, optimal: true, compensator: true, estimator: true, adaptation: true,
//             saturation: true}
//     optimal_inputs: both         # both | u1
//     compensator_channel: u1      # u1 | u2
//     couple_u1: false
//     compensator_zeta: false
//     anti_windup: true
//     sigma_dot_source: model      # model | filtered
//     adaptation_signal: prediction_error   # prediction_error | sliding_variable | tracking_error
//     estimator_target: error_dynamics      # error_dynamics | plant
//     estimator_type: t3           # t1 | t2 | t3: the default grid model of that type
//     estimator_model: model.json  # or a model file (path relative to this file)
//     u_max: 10.0
//     gains: {eta: 0.1, mu: 0.1}   # any names of ControllerGainInfo()
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/sim/scenario.hpp"

namespace t3tune {

struct SimConfig {
  Scenario scenario;
  ControllerConfig controller;  // controller.ts == scenario.ts
};

// The case study with the given preset.
SimConfig DefaultSimConfig(ControllerPreset preset = ControllerPreset::kDefault);
// A non-null preset_override replaces the file's controller.preset (the command line's --preset).
SimConfig ReadSimConfig(const std::string& path, const ControllerPreset* preset_override = nullptr);
// `source` names the text in messages; relative estimator_model paths resolve against `base_dir`.
// `name_lines` = false for a text the program generated (e.g. from a Python dict): its lines are not the
// user's, so messages name the key only.
SimConfig ParseSimConfig(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                         const ControllerPreset* preset_override = nullptr, bool name_lines = true);
struct YamlNode;  // io/yaml_node.hpp

// One `scenario:` block (its keys as in a config file), read through the checked reader: a tuning spec's
// ensemble members are such blocks. Relative file paths resolve against `base_dir`.
Scenario ParseScenarioBlock(const YamlNode& block, const std::string& base_dir);

// Applies {"gains": {"name": value, ...}} (e.g. a tuned parameter file) to a controller; InputError names
// `source` and the key.
void ApplyGainsJson(const nlohmann::json& j, const std::string& source, ControllerGains* gains);

// For summaries and parameter files: the scenario and the controller composition as JSON. The one controller
// serialiser: ControllerSettingsToJson writes the composition and every gain (the parameter file's
// "controller" object, read back by deploy/parameter_file.hpp), ControllerConfigToJson adds the estimator's
// model as "estimator_model" (summaries, tuned.json).
nlohmann::json ScenarioToJson(const Scenario& s);
nlohmann::json ControllerSettingsToJson(const ControllerConfig& c);
nlohmann::json ControllerConfigToJson(const ControllerConfig& c);

}  // namespace t3tune
