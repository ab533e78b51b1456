// t3tune compare [--out DIR] [--seeds N] [--threads N] [--preset default|paper]: the paper's Table 2.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "cli_checks.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "workflows/table2_experiment.hpp"

namespace t3tune::app {
namespace {

struct CompareOptions {
  std::string out_dir = "runs/compare";
  int seeds = 10;
  int threads = 0;
  double t_final = 10.0;
  std::string preset = "default";
  std::vector<double> variances = {0.0, 0.05, 0.1};
};

void RunCompare(const CompareOptions& o) {
  CheckOutputDirectory(o.out_dir, "--out");
  Table2Options t;
  ControllerPreset preset;
  if (!StringToControllerPreset(o.preset, &preset)) {
    throw InputError("--preset: expected paper or default, got '" + o.preset + "'");
  }
  t.controller = MakeControllerConfig(preset);
  t.seeds = o.seeds;
  t.threads = o.threads;
  t.variances = o.variances;
  t.scenario.t_final = o.t_final;
  std::string why;
  if (!t.IsValid(&why)) throw InputError("compare: " + why);
  std::fprintf(stderr, "t3tune compare: %zu types x %zu variances x %d seeds ...\n", t.types.size(),
               t.variances.size(), t.seeds);
  const Table2Result r = RunTable2Experiment(t);
  std::printf("Table 2 (closed loop, %s preset, process noise on z3', %d seeds, T = %g s)\n%s", o.preset.c_str(),
              o.seeds, o.t_final, r.FormatTable().c_str());
  std::printf("%d rollouts in %.2f s; written %s/table2.csv and %s/table2.json\n", r.rollouts, r.wall_seconds,
              o.out_dir.c_str(), o.out_dir.c_str());
  nlohmann::json j = r.ToJson();
  j["preset"] = o.preset;
  j["t_final"] = o.t_final;
  j["seeds"] = o.seeds;
  WriteCsvAtomic(o.out_dir + "/table2.csv", r.ToCsv());
  WriteJsonFileAtomic(o.out_dir + "/table2.json", j);
}

}  // namespace

void AddCompareCommand(CLI::App& app) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand("compare", "The paper's Table 2: T1/T2/T3 estimators x noise variances x seeds");
  cmd->footer(
      "Example:\n  t3tune compare --out runs/compare --seeds 10\n"
      "Estimation RMSE is the FLS estimate against the clean F(z) - F(zd) + d (SPEC section 1);\n"
      "mean +- standard deviation over the seeds, printed beside the paper's values.");
  cmd->add_option("--out", opts->out_dir, "Output directory (table2.csv, table2.json)")->capture_default_str();
  cmd->add_option("--seeds", opts->seeds, "Seeds per cell")->capture_default_str()->check(CLI::Range(1, 100000));
  AddThreadsOption(cmd, &opts->threads, "OpenMP threads (default: all cores)");
  cmd->add_option("--preset", opts->preset, "Controller preset: default or paper")->capture_default_str();
  cmd->add_option("--horizon", opts->t_final, "Horizon T [s]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--variances", opts->variances, "Process-noise variances")->delimiter(',')->capture_default_str();
  cmd->callback([opts] { RunCompare(*opts); });
}

}  // namespace t3tune::app
