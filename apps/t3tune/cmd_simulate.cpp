// t3tune simulate [--config C] [--preset paper|default] [--params P.json] [--out DIR]
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "t3tune/core/atomic_file_writer.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/rollout.hpp"
#include "workflows/simulate_job.hpp"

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
    throw InputError("--preset: '" + o.preset + "' is not one of " + ControllerPresetNames());
  }
  SimConfig config = o.config_path.empty() ? DefaultSimConfig(preset)
                                           : ReadSimConfig(o.config_path, has_preset ? &preset : nullptr);
  // Without --config, a tuned.json brings the scenario it was tuned on.
  if (!o.params_path.empty()) ApplySimulateParams(o.params_path, &config, o.config_path.empty());

  OutputDirectory out(o.out_dir, "--out");
  // trajectory.csv is written row by row as the simulation runs: memory does not grow with the horizon.
  AtomicFileWriter file(out.path() + "/trajectory.csv");
  TrajectoryCsvWriter csv([&file](const std::string& line) { file.Write(line); });
  Trajectory trajectory;
  trajectory.sink = [&csv](const TrajectoryRow& row) { csv.Add(row); };
  const SimulateJob job = RunSimulateJob(config, &trajectory);
  const RolloutResult& r = job.result;
  const RolloutMetrics& m = r.metrics;
  csv.Finish();
  file.Commit();
  WriteJsonFileAtomic(out.path() + "/summary.json", job.summary);
  out.Commit();
  std::printf("t3tune simulate: preset %s, %s, T = %g s: %s%s%s\n", ControllerPresetToString(config.controller.preset),
              IntegratorToString(config.scenario.integrator), config.scenario.t_final, RolloutStatusToString(r.status),
              r.diverged() ? " - " : "", r.reason.c_str());
  std::printf("  tracking_rmse %.4f  estimation_rmse %.4f  energy %.4g  peak_u %.4g  saturated %.2f %%  "
              "total_variation %.4g  final_error %.4g\n",
              m.tracking_rmse, m.estimation_rmse, m.energy, m.peak_u, 100.0 * m.saturated_fraction, m.total_variation,
              m.final_error);
  if (r.model_extrapolation >= 0.0) {
    std::printf("  model plant: %.1f %% of its evaluations outside the model's training range (clamped)\n",
                100.0 * r.model_extrapolation);
  }
  std::printf("  wrote %s/trajectory.csv and %s/summary.json\n", o.out_dir.c_str(), o.out_dir.c_str());
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Closed-loop simulation of the controller on the chained-form robot");
  cmd->footer(
      "Examples:\n"
      "  t3tune simulate --out runs/sim                  # case study, default preset, T = 10 s\n"
      "  t3tune simulate --preset paper --out runs/paper\n"
      "  printf 'scenario:\\n  measurement_noise: {variance: 0.01, seed: 3}\\n' > noisy.yaml\n"
      "  t3tune export --preset default --out deploy --name ctrl\n"
      "  t3tune simulate --config noisy.yaml --params deploy/ctrl_params.json --out runs/noisy\n"
      "Writes DIR/trajectory.csv (t, z, zd, e, u and its parts, sigma1, Fhat, F_true, the pose x, y, theta and\n"
      "v, omega, the reference's xd, yd, thetad) and DIR/summary.json (columns, keys and units:\n"
      "docs/formats.md; config keys: docs/formats.md#sim-config-yaml, plants and references: docs/scenarios.md).\n"
      "A tuned.json given to --params brings the scenario it was tuned on unless --config is given.\n"
      "A diverged run is reported in summary.json (\"diverged\": true) and is not an error.");
  cmd->add_option("--config", opts->config_path, "Simulation config (YAML; keys and defaults: docs/formats.md#sim-config-yaml)");
  cmd->add_option("--preset", opts->preset, "Controller preset: default, paper or hold_manifold (overrides the config's)");
  cmd->add_option("--params", opts->params_path, "JSON with {\"gains\": {name: value}} applied on top");
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->callback([opts] { RunSimulate(*opts); });
}

}  // namespace t3tune::app
