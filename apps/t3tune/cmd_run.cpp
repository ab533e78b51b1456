// t3tune run --out DIR: the main job of the README's first command (identify -> tune -> export on the
// paper's case study, with a short report and plots). See report/main_job.hpp for the steps.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "cli_checks.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/tune/tuning_spec.hpp"
#include "workflows/main_job.hpp"

namespace t3tune::app {
namespace {

void RunMain(const MainJobOptions& o) {
  CheckOutputDirectory(o.out_dir, "--out");
  // The spec is read again by the job's tuning step, after identification: a typo must fail before that.
  if (!o.spec_path.empty()) (void)ReadTuningSpec(o.spec_path, "");
  OutputDirectory out(o.out_dir, "--out");
  MainJobOptions staged = o;
  staged.out_dir = out.path();
  const MainJobReport r = RunMainJob(staged);
  out.Commit();
  std::fputs(r.text.c_str(), stdout);
  std::printf("Report: %s/report.txt (%zu files written under %s)\n", o.out_dir.c_str(), r.artefacts.size(),
              o.out_dir.c_str());
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto opts = std::make_shared<MainJobOptions>();
  CLI::App* cmd = app.add_subcommand("run", "The main job: identify -> tune -> export on the paper's case study");
  cmd->footer(
      "Examples:\n"
      "  t3tune run --out runs/case-study\n"
      "  t3tune run --out runs/quick --evaluations 10 --seeds 2 --no-table\n"
      "Writes identification/, tune/, export/, simulate/, compare/, plots/, report.txt and report.html under\n"
      "--out. The committed logs and the default spec are read from the t3tune sources.");
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--spec", opts->spec_path, "Tuning spec (default: tuning/paper.yaml)");
  cmd->add_option("--datasets", opts->datasets_dir, "Directory of the committed logs (default: datasets/)");
  cmd->add_option("--evaluations", opts->tune_evaluations, "Tuning budget (evaluations)")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--seeds", opts->compare_seeds, "Seeds per Table 2 cell")->capture_default_str()->check(CLI::Range(1, 10000));
  AddThreadsOption(cmd, &opts->threads, "Threads (default: all cores)");
  cmd->add_option("--ensemble", opts->ensemble_models,
                  "Also tune over a bootstrap ensemble of N plant models and validate those gains (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--seed", opts->seed, "Seed of the logging run and the tuner")->capture_default_str();
  cmd->add_flag("!--no-table", opts->identification_table, "Skip the identification table of the committed logs");
  cmd->add_flag("!--no-plots", opts->plots, "Skip the figures");
  cmd->callback([opts] { RunMain(*opts); });
}

}  // namespace t3tune::app
