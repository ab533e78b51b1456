// The data-driven flow's guard (workflows/data_driven_guard.hpp): the edge-slope continuation of a model, and
// the guarded flow over several data seeds, the truth simulated only to check the result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/dynamics/model_plant.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/bootstrap_ensemble.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tuner.hpp"
#include "documented_build.hpp"
#include "workflows/data_driven_guard.hpp"
#include "workflows/main_job.hpp"
#include "workflows/table2_experiment.hpp"

namespace t3tune {
namespace {

FlsModel CheapCaseStudyModel() {
  const IdentLog log = ReadIdentLog(std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.05.csv");
  IdentifyOptions fit = CaseStudyIdentifyOptions(FlsType::kT1);
  fit.mfs = {2};
  fit.num_threads = 1;
  IdentifySummary s;
  return Identify(log, fit, &s);
}

TEST(DataDrivenGuard, EdgeSlopePlantIsTheModelInsideAndAffineOutside) {
  const FlsModel model = CheapCaseStudyModel();
  const ModelPlant clamped(model, "m");
  const EdgeSlopePlant slope(model, "m");
  // Mid-range values of every input (so only z3 leaves the region below), and z3's centres.
  double mid[4] = {0, 0, 0, 0};
  std::vector<double> c;
  for (const FlsInput& in : model.inputs) {
    std::vector<double> sorted = in.centres;
    std::sort(sorted.begin(), sorted.end());
    const int k = in.name == "z1" ? 0 : in.name == "z2" ? 1 : in.name == "z3" ? 2 : 3;
    mid[k] = 0.5 * (sorted.front() + sorted.back());
    if (k == 2) c = sorted;
  }
  ASSERT_GE(c.size(), 2u);
  const double lo = c.front(), hi = c.back(), t = mid[3];
  const double u[2] = {0.0, 0.0};
  // Inside: the same bits as the model plant.
  for (double f : {0.1, 0.5, 0.9}) {
    const double z[3] = {mid[0], mid[1], lo + f * (hi - lo)};
    EXPECT_EQ(slope.F(z, t, u), clamped.F(z, t, u));
  }
  // Beyond the upper edge: continuous at the edge, affine in the distance, with the secant over the last
  // interval of centres (computed here from the clamped model: an independent evaluation).
  const double edge[3] = {mid[0], mid[1], hi}, back[3] = {mid[0], mid[1], c[c.size() - 2]};
  const double secant = (clamped.F(edge, t, u) - clamped.F(back, t, u)) / (hi - c[c.size() - 2]);
  for (double d : {0.01, 1.0, 10.0}) {
    const double z[3] = {mid[0], mid[1], hi + d};
    EXPECT_EQ(clamped.F(z, t, u), clamped.F(edge, t, u));  // the clamped model is flat there
    EXPECT_NEAR(slope.F(z, t, u), clamped.F(edge, t, u) + secant * d, 1e-12 * (1.0 + std::fabs(secant * d)));
  }
  // Below the lower edge, the secant over the first interval.
  const double low_edge[3] = {mid[0], mid[1], lo}, low_next[3] = {mid[0], mid[1], c[1]};
  const double low_secant = (clamped.F(low_next, t, u) - clamped.F(low_edge, t, u)) / (c[1] - lo);
  const double z[3] = {mid[0], mid[1], lo - 2.0};
  EXPECT_NEAR(slope.F(z, t, u), clamped.F(low_edge, t, u) - 2.0 * low_secant, 1e-12 * (1.0 + std::fabs(low_secant)));
  // The case study's F grows like z3 (dF/dz3 = 1): the data show it inside, the continuation keeps it.
  EXPECT_NEAR(secant, 1.0, 0.5);
  EXPECT_NEAR(low_secant, 1.0, 0.5);
  // Time beyond its range is clamped only.
  const double zin[3] = {mid[0], mid[1], mid[2]};
  EXPECT_EQ(slope.F(zin, 1e6, u), clamped.F(zin, 1e6, u));
  // A clone is the same function.
  const auto copy = slope.Clone();
  const double far[3] = {3.0, -2.0, hi + 4.0};
  EXPECT_EQ(copy->F(far, t, u), slope.F(far, t, u));
}


// The guarded flow over 5 data seeds (seed k: the closed-loop log the estimator is identified from), the plant
// model selected once on the committed log without its F_true column, a reduced budget (60 evaluations). The
// tuner and the guard read the log and the models only; the true plant is simulated afterwards, to check.
TEST(DataDrivenGuard, GuardedGainsAreNeverWorseOnTheTruthThanTheDefaultsOverFiveSeeds) {
  CsvTable full = ReadCsv(std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.05.csv");
  CsvTable logged;
  for (size_t c = 0; c < full.names.size(); ++c) {
    if (full.names[c] != kTruthColumn) logged.AddColumn(full.names[c], full.columns[c]);
  }
  const IdentLog log = ParseIdentLog(FormatCsv(logged), "case_study_var0.05.csv (without F_true)");
  const SelectionOptions so = PlantSelectionOptions(2);
  const IdentData data = PrepareIdentData(log, so.base.inputs, so.base.differentiator, so.base.split);
  const SelectionResult selection = SelectModel(data, so);
  BootstrapOptions b;  // the main job's held-out models
  b.num_models = MainJobOptions().guard_models;
  b.seed = 1;
  b.num_threads = 2;
  IdentifyOptions fit = selection.chosen_options;
  fit.num_threads = 1;
  const auto guard_plants = GuardPlants(selection.model, BootstrapEnsemble(data, fit, b).models);

  std::vector<double> improvement;
  int unguarded_worse = 0, fallbacks = 0;
  // Reduced workload (sanitizer build): seed 3, where the unguarded gains are worse and the guard falls back
  // (the accepting path runs in DataDrivenTuning and the main job's tests).
  const std::vector<std::uint64_t> seeds =
      testing::ReducedWorkload() ? std::vector<std::uint64_t>{3} : std::vector<std::uint64_t>{1, 2, 3, 4, 5};
  for (const std::uint64_t seed : seeds) {
    IdentifySummary es;
    const FlsModel estimator = Identify(ParseIdentLog(FormatCsv(ClosedLoopIdentLog(seed)), "closed-loop robot log"),
                                        EstimatorIdentifyOptions(FlsType::kT3), &es);
    TuningSpec truth = ReadTuningSpec(std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml");
    for (SpecScenario& s : truth.scenarios) s.config.controller.SetEstimatorModel(estimator);
    TuningSpec model = SpecOnPlants(truth, {std::make_shared<ModelPlant>(selection.model, "the log's model")});
    model.options.max_evaluations = 60;
    model.options.num_threads = 2;
    RolloutProblem problem(model);
    TuneSummary tune;
    Tune(model.options, &problem, &tune);
    const GuardResult guard = GuardTunedGains(truth, guard_plants, tune, GuardOptions(), 2);
    const double default_truth = EvaluateSpec(truth, tune.initial.x, 2).cost;
    const double unguarded = EvaluateSpec(truth, tune.best.x, 2).cost;
    const double guarded = EvaluateSpec(truth, guard.x, 2).cost;
    std::printf("seed %d: truth cost default %.4f, tuner's best %.4f, guarded %.4f (%s)\n", static_cast<int>(seed),
                default_truth, unguarded, guarded, guard.Summary().c_str());
    EXPECT_LE(guarded, default_truth) << "seed " << seed;
    unguarded_worse += unguarded > default_truth ? 1 : 0;
    fallbacks += guard.accepted ? 0 : 1;
    // A fallback returns exactly the default gains.
    if (!guard.accepted) {
      EXPECT_EQ(guard.x, tune.initial.x);
    }
    improvement.push_back(1.0 - guarded / default_truth);
  }
  EXPECT_GE(unguarded_worse, 1);  // the guard is needed: without it some seed's gains are worse than the defaults
  if (testing::WhyNotTheDocumentedBuild().empty()) {
    EXPECT_EQ(unguarded_worse, 1);  // seed 3, in both workloads
    EXPECT_EQ(fallbacks, 1);
  }
  if (seeds.size() == 5) {
    std::sort(improvement.begin(), improvement.end());
    std::printf("median truth-cost improvement %.3f\n", improvement[2]);
    EXPECT_GE(improvement[2], 0.15);
    if (testing::WhyNotTheDocumentedBuild().empty()) {  // docs/results.md's table: seed 3 falls back, median 26.6 %
      EXPECT_NEAR(improvement[2], 0.266, 0.0005);
    }
  }
}

}  // namespace
}  // namespace t3tune

namespace t3tune {
namespace {

struct GapRow {
  double default_truth, single_model, single_truth, ensemble_model, ensemble_truth;
};

// Single-model vs ensemble tuning on one plant, from its log only (the truth simulated afterwards): the plant
// model chosen by the main job's selection, fitted on the whole log (the single model) and on bootstrap
// resamples (3 to tune over, 3 more held out for the guard); 40 evaluations each.
GapRow EnsembleAgainstSingleModel(const IdentLog& log, const PlantPtr& true_plant, bool seeded_estimator) {
  const SelectionOptions so = PlantSelectionOptions(2);
  const IdentData data = PrepareIdentData(log, so.base.inputs, so.base.differentiator, so.base.split);
  const SelectionResult selection = SelectModel(data, so);
  IdentifyOptions fit = selection.chosen_options;
  fit.num_threads = 1;
  const FlsModel& single = selection.model;
  BootstrapOptions b;
  b.num_models = 6;
  b.seed = 1;
  b.num_threads = 2;
  const std::vector<FlsModel> boot = BootstrapEnsemble(data, fit, b).models;
  const std::vector<FlsModel> members(boot.begin(), boot.begin() + 3), held_out(boot.begin() + 3, boot.end());
  const auto guard_plants = GuardPlants(single, held_out);

  TuningSpec truth = ReadTuningSpec(std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml");
  for (SpecScenario& sc : truth.scenarios) {
    sc.config.scenario.plant = true_plant;
    if (seeded_estimator) {
      IdentifySummary es;
      static const FlsModel estimator = Identify(ParseIdentLog(FormatCsv(ClosedLoopIdentLog(1)), "closed-loop log"),
                                                 EstimatorIdentifyOptions(FlsType::kT3), &es);
      sc.config.controller.SetEstimatorModel(estimator);
    }
  }
  GapRow row;
  auto tune_on = [&](TuningSpec spec, bool quantile) {
    spec.options.max_evaluations = 40;
    spec.options.num_threads = 2;
    if (quantile) {
      spec.options.aggregate = TuneAggregate::kQuantile;
      spec.options.quantile = MainJobOptions().ensemble_quantile;
    }
    RolloutProblem problem(spec);
    TuneSummary tune;
    Tune(spec.options, &problem, &tune);
    const GuardResult g = GuardTunedGains(truth, guard_plants, tune, GuardOptions(), 2);
    return std::make_pair(EvaluateSpec(spec, g.x, 2).cost, EvaluateSpec(truth, g.x, 2).cost);
  };
  const TuningSpec single_spec = SpecOnPlants(truth, {std::make_shared<ModelPlant>(single, "single")});
  std::vector<PlantPtr> plants;
  for (const FlsModel& m : members) plants.push_back(std::make_shared<ModelPlant>(m, "member"));
  std::vector<double> defaults;
  for (const TunedGain& g : truth.variables) defaults.push_back(g.variable.initial);
  row.default_truth = EvaluateSpec(truth, defaults, 2).cost;
  std::tie(row.single_model, row.single_truth) = tune_on(single_spec, false);
  std::tie(row.ensemble_model, row.ensemble_truth) = tune_on(SpecOnPlants(truth, plants), true);
  std::printf("default truth %.4f; single: model %.4f truth %.4f gap %+.4f; ensemble (q %.2f): model %.4f truth %.4f gap %+.4f\n",
              row.default_truth, row.single_model, row.single_truth, row.single_truth - row.single_model,
              MainJobOptions().ensemble_quantile, row.ensemble_model, row.ensemble_truth,
              row.ensemble_truth - row.ensemble_model);
  return row;
}

TEST(DataDrivenEnsemble, GapAgainstTheSingleModelOnTheCaseStudyAndOnMild) {
  // Reduced workload (sanitizer build): the `mild` plant only.
  std::vector<GapRow> rows;
  if (!testing::ReducedWorkload()) {
    const IdentLog cs = ReadIdentLog(std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.05.csv");
    rows.push_back(EnsembleAgainstSingleModel(cs, std::make_shared<BuiltinPlant>(), true));
  }
  DatasetOptions d;
  d.function = PlantFunction::kMild;
  d.process_noise_variance = 0.05;
  d.seed = 1;
  const IdentLog mild_log = ParseIdentLog(FormatCsv(GenerateDataset(d)), "generated mild log");
  ChainedPlant mild;
  mild.function = PlantFunction::kMild;
  const GapRow m = EnsembleAgainstSingleModel(mild_log, std::make_shared<BuiltinPlant>(mild), false);
  rows.push_back(m);
  for (const GapRow& r : rows) {
    EXPECT_LE(r.single_truth, r.default_truth);    // the guard: never worse than the defaults
    EXPECT_LE(r.ensemble_truth, r.default_truth);
    // Measured: the quantile-aggregated ensemble narrows the model-to-truth gap on both plants (by 2.6x or
    // more in docs/results.md); asserted with half of that margin.
    EXPECT_LT(std::fabs(r.ensemble_truth - r.ensemble_model), 0.75 * std::fabs(r.single_truth - r.single_model));
  }
  if (testing::WhyNotTheDocumentedBuild().empty()) {  // docs/results.md's ensemble table
    if (rows.size() == 2) {
      const GapRow& a = rows[0];
      EXPECT_NEAR(a.single_truth - a.single_model, 0.805, 0.0005);
      EXPECT_NEAR(a.ensemble_truth - a.ensemble_model, 0.122, 0.0005);
      EXPECT_NEAR(a.ensemble_truth, 2.016, 0.0005);
      EXPECT_NEAR(a.single_truth, 2.193, 0.0005);
    }
    EXPECT_NEAR(m.single_truth - m.single_model, 0.804, 0.0005);
    EXPECT_NEAR(m.ensemble_truth - m.ensemble_model, 0.302, 0.0005);
    EXPECT_NEAR(m.single_truth, 1.482, 0.0005);
    EXPECT_NEAR(m.ensemble_truth, 1.517, 0.0005);
  }
}

}  // namespace
}  // namespace t3tune
