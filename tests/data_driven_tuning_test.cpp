// Tuning on an identified model, validated on the truth (the main job's data-driven steps, main_job.hpp).
// The tuner's inputs are built from the robot's logs alone: their F_true columns are dropped before anything
// reads them; the plant model is the cross-validated selection's choice on the committed open-loop log, the
// estimator is seeded from a closed-loop log (as in the main job), and every scenario the tuner simulates has
// the model as its plant (checked). The true plant (the case study's F + d) is then simulated only to validate
// the default and the tuned gains on the spec's scenarios. Same flow, seed and budget as `t3tune run`: the
// numbers are the main job's (docs/results.md).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/dynamics/model_plant.hpp"
#include "t3tune/ident/bootstrap_ensemble.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tune_outputs.hpp"
#include "t3tune/tune/tuner.hpp"
#include "documented_build.hpp"
#include "workflows/data_driven_guard.hpp"
#include "workflows/main_job.hpp"
#include "workflows/table2_experiment.hpp"

namespace t3tune {
namespace {

// A log as a robot would record it: the columns without F_true.
IdentLog WithoutTruth(const CsvTable& full, const std::string& source) {
  CsvTable logged;
  for (size_t c = 0; c < full.names.size(); ++c) {
    if (full.names[c] != kTruthColumn) logged.AddColumn(full.names[c], full.columns[c]);
  }
  return ParseIdentLog(FormatCsv(logged), source + " (without F_true)");
}

IdentLog RobotLogWithoutTruth(const std::string& path) { return WithoutTruth(ReadCsv(path), path); }

TEST(DataDrivenTuning, GainsTunedOnTheIdentifiedModelLowerTheTruePlantsCost) {
  const IdentLog log = RobotLogWithoutTruth(std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.05.csv");
  ASSERT_FALSE(log.HasColumn(kTruthColumn));
  const SelectionOptions so = PlantSelectionOptions(2);
  const SelectionResult selection =
      SelectModel(PrepareIdentData(log, so.base.inputs, so.base.differentiator, so.base.split), so);

  // The estimator seeded as the main job seeds it: a T3 model of Delta identified from a closed-loop log of
  // the robot under the default gains (the log's truth column dropped as well).
  IdentifySummary estimator_summary;
  const FlsModel estimator = Identify(WithoutTruth(ClosedLoopIdentLog(1), "closed-loop robot log"),
                                      EstimatorIdentifyOptions(FlsType::kT3), &estimator_summary);

  TuningSpec truth = ReadTuningSpec(std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml");
  for (SpecScenario& s : truth.scenarios) s.config.controller.SetEstimatorModel(estimator);
  TuningSpec model = SpecOnPlants(truth, {std::make_shared<ModelPlant>(selection.model, "the log's model")});
  ASSERT_EQ(model.scenarios.size(), truth.scenarios.size());
  for (const SpecScenario& s : model.scenarios) {
    ASSERT_EQ(s.config.scenario.plant->Describe().at("kind"), "model") << s.name;  // the tuner never sees F_true
  }
  // The main job's budget; a reduced workload (sanitizer build) runs the same flow with 30 evaluations and
  // checks what holds for any budget (the tuner improves the model's cost, the guard never loses on the truth).
  model.options.max_evaluations = testing::ReducedWorkload() ? 30 : 150;
  model.options.num_threads = 2;
  RolloutProblem problem(model);
  TuneSummary tune;
  Tune(model.options, &problem, &tune);
  ASSERT_LT(tune.best_cost(), tune.initial_cost());

  // The guard, as the main job runs it: held-out bootstrap refits of the chosen candidate (seed 1) and the
  // model's edge-slope continuation; the gains returned are its pick (data_driven_guard.hpp).
  BootstrapOptions b;
  b.num_models = MainJobOptions().guard_models;
  b.seed = 1;
  b.num_threads = 2;
  IdentifyOptions fit = selection.chosen_options;
  fit.num_threads = 1;
  const IdentData data = PrepareIdentData(log, so.base.inputs, so.base.differentiator, so.base.split);
  GuardOptions guard_options;
  guard_options.candidates = MainJobOptions().guard_candidates;
  const GuardResult guard =
      GuardTunedGains(truth, GuardPlants(selection.model, BootstrapEnsemble(data, fit, b).models), tune, guard_options, 2);
  std::printf("guard: %s\n", guard.Summary().c_str());

  const MainJobSide default_truth = EvaluateSpec(truth, tune.initial.x, 2);
  const MainJobSide tuned_truth = EvaluateSpec(truth, guard.x, 2);
  // The initial point is the spec's default gains: on the truth it is the cost tuning on the truth starts from.
  EXPECT_EQ(default_truth.diverged, 0);
  EXPECT_EQ(tuned_truth.diverged, 0);
  const double lowered = 1.0 - tuned_truth.cost / default_truth.cost;
  std::printf("chosen %s; truth cost default %.4f -> tuned on the model %.4f (%.1f %% lower); model %.4f -> %.4f\n",
              selection.candidates[static_cast<size_t>(selection.chosen)].candidate.Name().c_str(), default_truth.cost,
              tuned_truth.cost, 100.0 * lowered, tune.initial_cost(), tune.best_cost());
  EXPECT_LE(tuned_truth.cost, default_truth.cost);
  if (!testing::ReducedWorkload()) {
    EXPECT_GE(lowered, 0.25);
  }
}

// Tuning over a bootstrap ensemble of plant models (each model x each spec scenario one scenario of the
// tuner's mean): the models and the tuner's whole history are the same bytes with 1 and 2 threads.
TEST(DataDrivenTuning, EnsembleTuningIsTheSameBytesForOneAndTwoThreads) {
  const IdentLog log = RobotLogWithoutTruth(std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.05.csv");
  IdentifyOptions fit = CaseStudyIdentifyOptions(FlsType::kT1);
  fit.mfs = {2};  // a cheap model: the property is about the ensemble's tuning, not the fit
  fit.num_threads = 1;
  const IdentData data = PrepareIdentData(log, fit.inputs, fit.differentiator, fit.split);
  const TuningSpec truth = ReadTuningSpec(std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml");
  std::string bytes[2];
  for (int threads : {1, 2}) {
    BootstrapOptions b;
    b.num_models = 2;
    b.seed = 3;
    b.num_threads = threads;
    const BootstrapResult ensemble = BootstrapEnsemble(data, fit, b);
    std::vector<PlantPtr> plants;
    for (const FlsModel& m : ensemble.models) plants.push_back(std::make_shared<ModelPlant>(m, "bootstrap"));
    TuningSpec spec = SpecOnPlants(truth, plants);
    ASSERT_EQ(spec.scenarios.size(), 2 * truth.scenarios.size());
    EXPECT_EQ(spec.scenarios[truth.scenarios.size()].name, "model_1/" + truth.scenarios[0].name);
    spec.options.max_evaluations = 6;
    spec.options.num_threads = threads;
    RolloutProblem problem(spec);
    TuneSummary tune;
    Tune(spec.options, &problem, &tune);
    for (const FlsModel& m : ensemble.models) bytes[threads - 1] += ModelToJson(m).dump();
    bytes[threads - 1] += FormatCsv(TuneHistoryTable(tune));
  }
  EXPECT_EQ(bytes[0], bytes[1]);
}

}  // namespace
}  // namespace t3tune
