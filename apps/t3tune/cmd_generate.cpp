// t3tune generate-log --out LOG.csv [--process-variance V] [--measurement-variance V] [--seed S] ...
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune::app {
namespace {

struct GenerateOptions {
  DatasetOptions dataset;
  std::string function = "case_study", disturbance = "case_study", out_path;
  unsigned long long seed = 1;
};

void RunGenerate(GenerateOptions o) {
  CheckOutputFile(o.out_path, "--out");
  if (!StringToPlantFunction(o.function, &o.dataset.function)) {
    throw InputError("--function: unknown '" + o.function + "' (expected case_study, mild or zero)");
  }
  if (!StringToDisturbance(o.disturbance, &o.dataset.disturbance)) {
    throw InputError("--disturbance: unknown '" + o.disturbance + "' (expected case_study or zero)");
  }
  o.dataset.seed = o.seed;
  std::string why;
  if (!o.dataset.IsValid(&why)) throw InputError("generate-log: " + why);
  const CsvTable log = GenerateDataset(o.dataset);
  WriteCsvAtomic(o.out_path, log);
  std::printf("t3tune generate-log: %zu rows (%d experiments of %g s) written to %s\n", log.NumRows(),
              o.dataset.num_experiments, o.dataset.experiment_seconds, o.out_path.c_str());
}

}  // namespace

void AddGenerateCommand(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand("generate-log", "Generate a synthetic identification log of the plant");
  cmd->footer(
      "Example:\n  t3tune generate-log --out log.csv --process-variance 0.05 --seed 2\n"
      "Columns: t, z1, z2, z3, u1, u2, F_true (= F(z) + d(t) at the noise-free state).\n"
      "The plant is integrated open loop with RK4 under sums of sines, as several short experiments\n"
      "separated by time gaps (the z3 mode is unstable). Units and columns: docs/formats.md#log-csv.");
  cmd->add_option("--out", o->out_path, "Output CSV")->required();
  cmd->add_option("--function", o->function, "F: case_study, mild or zero")->capture_default_str();
  cmd->add_option("--disturbance", o->disturbance, "d: case_study or zero")->capture_default_str();
  cmd->add_option("--process-variance", o->dataset.process_noise_variance, "Variance of w on z3'")
      ->capture_default_str();
  cmd->add_option("--measurement-variance", o->dataset.measurement_noise_variance,
                  "Variance of the noise on the logged z1, z2, z3")
      ->capture_default_str();
  cmd->add_option("--experiments", o->dataset.num_experiments, "Number of experiments")->capture_default_str();
  cmd->add_option("--experiment-seconds", o->dataset.experiment_seconds, "Length of each experiment (s)")
      ->capture_default_str();
  cmd->add_option("--gap-seconds", o->dataset.gap_seconds, "Time gap between experiments (s)")->capture_default_str();
  cmd->add_option("--amplitude", o->dataset.sine_amplitude, "State excursion per sine")->capture_default_str();
  cmd->add_option("--digits", o->dataset.significant_digits, "Significant digits written")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  cmd->callback([o] { RunGenerate(*o); });
}

}  // namespace t3tune::app
