// t3tune compare [--out DIR] [--log L.csv] [--gains common,tuned] [--seeds N] ...: the paper's Table 2, fair.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "cli_checks.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/json_file.hpp"
#include "workflows/run_plots.hpp"
#include "workflows/figure.hpp"
#include "workflows/table2_experiment.hpp"
#include "workflows/table2_sensitivity.hpp"

namespace t3tune::app {
namespace {

struct CompareOptions {
  std::string out_dir = "runs/compare";
  std::string log_path;  // empty: ClosedLoopIdentLog(log_seed)
  std::uint64_t log_seed = 1;
  int seeds = 20;
  int threads = 0;
  double t_final = 10.0;
  std::string preset = "default";
  std::vector<std::string> gains = {"common"};
  std::string spec = std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml";
  int tune_evaluations = 60;
  double initial_spread = 0.1;
  std::vector<double> process = Table2Options().process_intensities;
  std::vector<double> measurement = Table2Options().measurement_intensities;
  bool plot = true;
  bool sensitivity = false;                  // repeat the experiment per sensitivity cell
  std::vector<std::string> sensitivity_cells;  // empty: all
};

// --sensitivity: the same experiment per sensitivity cell (the cells' logs are generated: --log is not used).
void RunCompareSensitivity(const CompareOptions& o, const Table2Options& base) {
  Table2SensitivityOptions s;
  s.base = base;
  s.log_seed = o.log_seed;
  s.cells = o.sensitivity_cells;
  std::string why;
  if (!o.log_path.empty()) throw InputError("--sensitivity: the cells' logs are generated; drop --log");
  if (!s.IsValid(&why)) throw InputError("compare --sensitivity: " + why);
  OutputDirectory out(o.out_dir, "--out");
  std::fprintf(stderr, "t3tune compare --sensitivity: %zu cells x %zu intensities x %d seeds ...\n",
               s.cells.empty() ? Table2SensitivityCellNames().size() : s.cells.size(),
               base.process_intensities.size() + base.measurement_intensities.size(), base.seeds);
  const Table2Sensitivity r = RunTable2Sensitivity(s);
  const std::string table = r.FormatTable();
  std::printf("Table 2 per sensitivity cell (%s preset, T = %g s, common gains, each type identified from the cell's "
              "log)\n%s",
              o.preset.c_str(), o.t_final, table.c_str());
  nlohmann::json j = r.ToJson();
  j["preset"] = o.preset;
  j["t_final"] = o.t_final;
  j["seeds"] = o.seeds;
  j["log_seed"] = o.log_seed;
  WriteJsonFileAtomic(out.path() + "/table2_sensitivity.json", j);
  WriteFileAtomic(out.path() + "/table2_sensitivity.md", table);
  out.Commit();
  std::printf("%zu cells in %.2f s; written %s/table2_sensitivity.json and %s/table2_sensitivity.md\n", r.cells.size(),
              r.wall_seconds, o.out_dir.c_str(), o.out_dir.c_str());
}

void RunCompare(const CompareOptions& o) {
  CheckOutputDirectory(o.out_dir, "--out");
  Table2Options t;
  ControllerPreset preset;
  if (!StringToControllerPreset(o.preset, &preset)) {
    throw InputError("--preset: expected one of " + ControllerPresetNames() + ", got '" + o.preset + "'");
  }
  t.controller = MakeControllerConfig(preset);
  t.gains.clear();
  for (const std::string& g : o.gains) {
    if (g == "common") t.gains.push_back(Table2Gains::kCommon);
    else if (g == "tuned") t.gains.push_back(Table2Gains::kTuned);
    else throw InputError("--gains: expected common or tuned, got '" + g + "'");
  }
  t.tuning_spec = o.spec;
  t.tune_evaluations = o.tune_evaluations;
  t.seeds = o.seeds;
  t.threads = o.threads;
  t.initial_error_spread = o.initial_spread;
  t.process_intensities = o.process;
  t.measurement_intensities = o.measurement;
  t.scenario.t_final = o.t_final;
  std::string why;
  if (!t.IsValid(&why)) throw InputError("compare: " + why);
  if (o.sensitivity) {
    RunCompareSensitivity(o, t);
    return;
  }
  const IdentLog log = o.log_path.empty()
                           ? ParseIdentLog(FormatCsv(ClosedLoopIdentLog(o.log_seed)), "closed-loop log (generated)")
                           : ReadIdentLog(o.log_path);
  OutputDirectory out(o.out_dir, "--out");  // locked before the long work
  std::fprintf(stderr, "t3tune compare: %zu types identified from %s; %zu gains modes x %zu intensities x %d seeds ...\n",
               t.types.size(), o.log_path.empty() ? "a generated closed-loop log" : o.log_path.c_str(),
               t.gains.size(), t.process_intensities.size() + t.measurement_intensities.size(), t.seeds);
  const Table2Result r = RunTable2Experiment(log, t);
  std::printf("Table 2 (closed loop, %s preset, T = %g s, each type identified from the same log)\n%s", o.preset.c_str(),
              o.t_final, r.FormatTable().c_str());
  nlohmann::json j = r.ToJson();
  j["preset"] = o.preset;
  j["t_final"] = o.t_final;
  j["seeds"] = o.seeds;
  j["log"] = o.log_path.empty() ? nlohmann::json("generated, seed " + std::to_string(o.log_seed)) : nlohmann::json(o.log_path);
  const CsvTable csv = r.ToCsv();
  WriteCsvAtomic(out.path() + "/table2.csv", csv);
  WriteJsonFileAtomic(out.path() + "/table2.json", j);
  std::string written = o.out_dir + "/table2.csv and " + o.out_dir + "/table2.json";
  if (o.plot && GnuplotAvailable()) written += ", " + out.FinalName(PlotTable2({"table2", "table2", csv}, out.path()));
  out.Commit();
  std::printf("%d rollouts in %.2f s; written %s\n", r.rollouts, r.wall_seconds, written.c_str());
}

}  // namespace

void AddCompareCommand(CLI::App& app) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "The paper's Table 2: T1/T2/T3 each identified from one log, x noise intensities x seeds");
  cmd->footer(
      "Examples:\n"
      "  t3tune compare --out runs/quick --seeds 3 --horizon 3 --process-intensities 0,0.1 --measurement-intensities 0\n"
      "The full experiment: `t3tune compare --out runs/compare --seeds 20 --gains common,tuned`.\n"
      "Per sensitivity cell (docs/results.md): `t3tune compare --out runs/sens --sensitivity --seeds 10\n"
      "  --process-intensities 0,0.01 --measurement-intensities 1e-6`.\n"
      "Each type is identified on its own from the same log (generated, or --log) with the same options.\n"
      "Noise is an intensity (PSD): process q [unit^2/s] held per Ts with variance q/Ts on z3', measurement\n"
      "r [unit^2 s] with variance r/Ts on each measured z_i. Estimation RMSE: the FLS estimate against the clean\n"
      "F(z) - F(zd) + d, also over t < 2 s and t >= 2 s beside the trivial estimate 0. Mean +- 95 % interval over\n"
      "the seeds; p = paired Wilcoxon signed-rank test against the previous type (T2 vs T1, T3 vs T2).\n"
      "Columns and units: docs/formats.md#table-2-csv.");
  cmd->add_option("--out", opts->out_dir, "Output directory (table2.csv, table2.json, table2.png)")->capture_default_str();
  cmd->add_option("--log", opts->log_path, "Identification log (CSV with t, e1, e3, F_true ...); default: generated");
  cmd->add_option("--log-seed", opts->log_seed, "Seed of the generated identification log")->capture_default_str();
  cmd->add_option("--seeds", opts->seeds, "Seeds per cell")->capture_default_str()->check(CLI::Range(1, 100000));
  AddThreadsOption(cmd, &opts->threads, "OpenMP threads (default: all cores)");
  cmd->add_option("--preset", opts->preset, "Controller preset of the common gains: default, paper or hold_manifold")
      ->capture_default_str();
  cmd->add_option("--gains", opts->gains, "common (one untuned set) and/or tuned (re-tuned per type)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--spec", opts->spec, "Tuning spec for --gains tuned")->capture_default_str();
  cmd->add_option("--tune-evaluations", opts->tune_evaluations, "Tuning budget per type")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--initial-spread", opts->initial_spread, "Std of the per-seed perturbation of e(0)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--horizon", opts->t_final, "Horizon T [s]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--process-intensities", opts->process, "Process-noise intensities q [unit^2/s]")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--measurement-intensities", opts->measurement, "Measurement-noise intensities r [unit^2 s]")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_flag("!--no-plot", opts->plot, "Do not draw table2.png");
  cmd->add_flag("--sensitivity", opts->sensitivity,
                "Repeat the experiment per sensitivity cell (MF count, Ts, e(0), plant mild; common gains): "
                "table2_sensitivity.md/.json");
  cmd->add_option("--sensitivity-cells", opts->sensitivity_cells,
                  "Cells of --sensitivity (default all): base, '3 x 3 MFs', '7 x 7 MFs', 'Ts = 5 ms', 'Ts = 10 ms', "
                  "'e(0) x 0.5', 'e(0) x 2', 'plant mild'")
      ->delimiter(',');
  cmd->callback([opts] { RunCompare(*opts); });
}

}  // namespace t3tune::app
