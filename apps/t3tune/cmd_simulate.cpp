// t3tune simulate [--config C] [--preset paper|default] [--params P.json] [--out DIR]
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/deploy/parameter_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/rollout.hpp"

namespace t3tune::app {
namespace {

struct SimulateOptions {
  std::string config_path, preset, params_path, out_dir = "runs/simulate";
};

void RunSimulate(const SimulateOptions& o) {
  CheckOutputDirectory(o.out_dir, "--out");
  ControllerPreset preset = ControllerPreset::kDefault;
  const bool has_preset = !o.preset.empty();
  if (has_preset && !StringToControllerPreset(o.preset, &preset)) {
    throw InputError("--preset: '" + o.preset + "' is not one of default, paper");
  }
  SimConfig config = o.config_path.empty() ? DefaultSimConfig(preset)
                                           : ReadSimConfig(o.config_path, has_preset ? &preset : nullptr);
  if (!o.params_path.empty()) {
    // A document with a "format" (t3tune-params/1, or tune's tuned.json with its whole controller) replaces
    // the controller, and any other format or version is refused; a plain {"gains": {...}} object only sets
    // those gains.
    const nlohmann::json j = ReadJsonFile(o.params_path);
    if (j.is_object() && j.contains("format")) {
      config.controller = ParameterFileFromEitherJson(j, o.params_path).controller;
      if (config.controller.ts != config.scenario.ts) {
        throw InputError(o.params_path + ": controller.ts = " + std::to_string(config.controller.ts) +
                         " differs from the scenario's ts = " + std::to_string(config.scenario.ts));
      }
    } else {
      ApplyGainsJson(j, o.params_path, &config.controller.gains);
    }
  }

  RolloutWorkspace ws(config.controller);
  Trajectory trajectory;
  const RolloutResult r = Simulate(config.controller, config.scenario, &ws, &trajectory);
  const RolloutMetrics& m = r.metrics;
  nlohmann::json summary = {{"tracking_rmse", m.tracking_rmse},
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
                            {"preset", ControllerPresetToString(config.controller.preset)},
                            {"integrator", IntegratorToString(config.scenario.integrator)},
                            {"scenario", ScenarioToJson(config.scenario)},
                            {"controller", ControllerConfigToJson(config.controller)}};
  WriteCsvAtomic(o.out_dir + "/trajectory.csv", TrajectoryToCsv(trajectory));
  WriteJsonFileAtomic(o.out_dir + "/summary.json", summary);
  std::printf("t3tune simulate: preset %s, %s, T = %g s: %s%s%s\n", ControllerPresetToString(config.controller.preset),
              IntegratorToString(config.scenario.integrator), config.scenario.t_final, RolloutStatusToString(r.status),
              r.diverged() ? " - " : "", r.reason.c_str());
  std::printf("  tracking_rmse %.4f  estimation_rmse %.4f  energy %.4g  peak_u %.4g  saturated %.2f %%  "
              "total_variation %.4g  final_error %.4g\n",
              m.tracking_rmse, m.estimation_rmse, m.energy, m.peak_u, 100.0 * m.saturated_fraction, m.total_variation,
              m.final_error);
  std::printf("  wrote %s/trajectory.csv and %s/summary.json\n", o.out_dir.c_str(), o.out_dir.c_str());
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Closed-loop simulation of the controller on the chained-form robot");
  cmd->footer(
      "Examples:\n  t3tune simulate --out runs/sim                  # case study, default preset, T = 10 s\n"
      "  t3tune simulate --preset paper --out runs/paper\n"
      "  t3tune simulate --config tests/data/configs/noisy.yaml --params tuned.json --out runs/tuned\n"
      "Writes DIR/trajectory.csv (t, z, zd, e, u and its parts, sigma1, Fhat, F_true, ...) and DIR/summary.json.\n"
      "A diverged run is reported in summary.json (\"diverged\": true) and is not an error.");
  cmd->add_option("--config", opts->config_path, "Simulation config (YAML; see docs/simulator.md)");
  cmd->add_option("--preset", opts->preset, "Controller preset: default or paper (overrides the config's)");
  cmd->add_option("--params", opts->params_path, "JSON with {\"gains\": {name: value}} applied on top");
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->callback([opts] { RunSimulate(*opts); });
}

}  // namespace t3tune::app
