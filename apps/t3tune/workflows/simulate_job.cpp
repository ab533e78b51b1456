#include "workflows/simulate_job.hpp"

#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/deploy/parameter_file.hpp"

namespace t3tune {

void ApplySimulateParams(const std::string& params_path, SimConfig* config, bool take_scenario) {
  ApplySimulateParamsJson(ReadJsonFile(params_path), params_path, config, take_scenario);
}

void ApplySimulateParamsJson(const nlohmann::json& j, const std::string& params_path, SimConfig* config,
                             bool take_scenario) {
  // A document with a "format" (a parameter file or tune's tuned.json) replaces the controller, and any other
  // format or version is refused; it may carry the scenario it was tuned on, which replaces the scenario when
  // take_scenario (no config given). A plain {"gains": {...}} object only sets those gains.
  if (j.is_object() && j.contains("format")) {
    const ParameterFile pf = ParameterFileFromEitherJson(j, params_path);
    if (take_scenario && !pf.scenario.is_null()) {
      config->scenario = ParseSimConfig(nlohmann::json{{"scenario", pf.scenario}}.dump(), params_path + ": scenario",
                                        "", nullptr, /*name_lines=*/false).scenario;
    }
    config->controller = pf.controller;
    if (config->controller.ts != config->scenario.ts) {
      throw InputError(params_path + ": controller.ts = " + std::to_string(config->controller.ts) +
                       " differs from the scenario's ts = " + std::to_string(config->scenario.ts));
    }
  } else {
    ApplyGainsJson(j, params_path, &config->controller.gains);
  }
}

SimulateJob RunSimulateJob(const SimConfig& config, Trajectory* trajectory, const std::atomic<bool>* cancel) {
  RolloutWorkspace ws(config.controller);
  ws.cancel = cancel;
  SimulateJob job;
  job.result = Simulate(config.controller, config.scenario, &ws, trajectory);
  const RolloutResult& r = job.result;
  const RolloutMetrics& m = r.metrics;
  job.summary = {{"tracking_rmse", m.tracking_rmse},
                 {"estimation_rmse", m.estimation_rmse},
                 {"energy", m.energy},
                 {"peak_u", m.peak_u},
                 {"saturated_fraction", m.saturated_fraction},
                 {"total_variation", m.total_variation},
                 {"final_error", m.final_error},
                 {"diverged", r.diverged()},
                 {"status", RolloutStatusToString(r.status)},
                 {"reason", r.reason},
                 {"diverged_time", r.diverged_time},
                 {"samples", m.samples},
                 {"rhs_evaluations", r.rhs_evaluations},
                 {"model_extrapolation", r.model_extrapolation < 0.0 ? nlohmann::json(nullptr)
                                                                     : nlohmann::json(r.model_extrapolation)},
                 {"preset", ControllerPresetToString(config.controller.preset)},
                 {"integrator", IntegratorToString(config.scenario.integrator)},
                 {"scenario", ScenarioToJson(config.scenario)},
                 {"controller", ControllerConfigToJson(config.controller)}};
  return job;
}

}  // namespace t3tune
