// The Table 2 experiment on a reduced budget (CI-sized): its fairness (each type identified on its own from the
// same log with the same options, the models used in the loop are exactly those), its seeds (distinct, paired
// across types), its statistics (the table's p-values are those of the per-seed values) and its noise scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "t3tune/ident/identify.hpp"
#include "t3tune/sim/noise.hpp"
#include "t3tune/sim/rollout.hpp"
#include "workflows/table2_experiment.hpp"

namespace t3tune {
namespace {

double MaxCentreDifference(const FlsModel& a, const FlsModel& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.inputs.size(); ++i) {
    for (size_t k = 0; k < a.inputs[i].centres.size(); ++k) {
      d = std::max(d, std::fabs(a.inputs[i].centres[k] - b.inputs[i].centres[k]));
    }
  }
  return d;
}

class Table2Reduced : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    log_ = new IdentLog(ParseIdentLog(FormatCsv(ClosedLoopIdentLog(1)), "closed-loop log"));
    options_ = new Table2Options();
    options_->identify.max_iterations = 15;  // reduced budget; the same for every type
    options_->process_intensities = {0.0, 1e-2};
    options_->measurement_intensities = {1e-6};
    options_->seeds = 20;
    options_->scenario.t_final = 3.0;
    options_->threads = 2;
    result_ = new Table2Result(RunTable2Experiment(*log_, *options_));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete options_;
    delete log_;
  }
  static IdentLog* log_;
  static Table2Options* options_;
  static Table2Result* result_;
};

IdentLog* Table2Reduced::log_ = nullptr;
Table2Options* Table2Reduced::options_ = nullptr;
Table2Result* Table2Reduced::result_ = nullptr;

TEST_F(Table2Reduced, EachTypeIsIdentifiedOnItsOwnFromTheSameLog) {
  const Table2Result& r = *result_;
  ASSERT_EQ(r.identifications.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const Table2Identification& id = r.identifications[k];
    EXPECT_EQ(id.type, options_->types[k]);
    EXPECT_EQ(id.model.type, id.type);
    EXPECT_EQ(id.model.slices.size(), id.type == FlsType::kT3 ? 3u : 1u);
    // The same options but the type.
    EXPECT_EQ(id.options.inputs, options_->identify.inputs);
    EXPECT_EQ(id.options.mfs, options_->identify.mfs);
    EXPECT_EQ(id.options.max_iterations, options_->identify.max_iterations);
    EXPECT_EQ(id.options.frame, options_->identify.frame);
    // An independent identification of this type from the log gives the same model, bit for bit.
    IdentifyOptions io = options_->identify;
    io.type = id.type;
    IdentifySummary s;
    const FlsModel direct = Identify(*log_, io, &s);
    EXPECT_EQ(direct.upper_rules, id.model.upper_rules) << FlsTypeToString(id.type);
    EXPECT_EQ(direct.lower_rules, id.model.lower_rules) << FlsTypeToString(id.type);
    EXPECT_EQ(MaxCentreDifference(direct, id.model), 0.0) << FlsTypeToString(id.type);
  }
  // No type is the cut-down T3: each fitted its own MF centres and consequents.
  const FlsModel& t3 = r.identifications[2].model;
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_GT(MaxCentreDifference(r.identifications[k].model, t3), 1e-3) << k;
    double rule_gap = 0.0;
    for (size_t l = 0; l < t3.upper_rules.size(); ++l) {
      rule_gap = std::max(rule_gap, std::fabs(r.identifications[k].model.upper_rules[l] - t3.upper_rules[l]));
    }
    EXPECT_GT(rule_gap, 1e-3) << k;
  }
}

TEST_F(Table2Reduced, CellsUseTheIdentifiedModelsAndDistinctPairedSeeds) {
  const Table2Result& r = *result_;
  ASSERT_EQ(r.cells.size(), 3u * 3u);  // (2 process + 1 measurement intensities) x 3 types
  EXPECT_EQ(r.rollouts, 9 * 20);
  // Seed 1 of the T1 cell without noise, re-simulated directly with the identified T1 model.
  const Table2Cell* cell = r.Find(Table2Gains::kCommon, NoiseKind::kProcess, 0.0, FlsType::kT1);
  ASSERT_NE(cell, nullptr);
  ControllerConfig c = options_->controller;
  c.SetEstimatorModel(r.identifications[0].model);
  Scenario s = options_->scenario;
  GaussianNoise initial(1 + 7777777, options_->initial_error_spread * options_->initial_error_spread);
  for (double& e : s.initial_error) e += initial.Next();
  s.process_seed = 1;
  s.measurement_seed = 1000003 + 1;
  RolloutWorkspace ws(c);
  const RolloutResult direct = Simulate(c, s, &ws);
  EXPECT_EQ(direct.metrics.tracking_rmse, cell->tracking.values[0]);
  EXPECT_EQ(direct.metrics.estimation_rmse, cell->estimation.values[0]);
  // Without noise the seeds still differ (through the initial error): 20 distinct values, not one repeated.
  for (const Table2Cell& x : r.cells) {
    const std::set<double> distinct(x.tracking.values.begin(), x.tracking.values.end());
    EXPECT_EQ(distinct.size(), 20u) << FlsTypeToString(x.type) << " " << x.intensity;
    EXPECT_GT(x.tracking.summary.half_width, 0.0);
  }
  // The p-values are the paired test of the per-seed values against the previous type's cell.
  const Table2Cell* t2 = r.Find(Table2Gains::kCommon, NoiseKind::kMeasurement, 1e-6, FlsType::kT2);
  const Table2Cell* t1 = r.Find(Table2Gains::kCommon, NoiseKind::kMeasurement, 1e-6, FlsType::kT1);
  ASSERT_TRUE(t1 != nullptr && t2 != nullptr);
  EXPECT_TRUE(t2->compared);
  EXPECT_EQ(t2->compared_with, FlsType::kT1);
  EXPECT_EQ(t2->estimation_test.p_value, WilcoxonSignedRank(t2->estimation.values, t1->estimation.values).p_value);
  EXPECT_FALSE(t1->compared);
  // The measurement intensity 1e-6 unit^2 s is a per-sample variance of 1e-6 / 1e-3 = 1e-3.
  EXPECT_DOUBLE_EQ(t2->variance, 1e-3);
}

TEST_F(Table2Reduced, WindowsSplitTheEstimationError) {
  // mean square over the horizon = weighted mean of the windows' (t < 2 s: 2000 samples; t >= 2 s: 1001).
  for (const Table2Cell& c : result_->cells) {
    for (size_t k = 0; k < c.estimation.values.size(); ++k) {
      const double e0 = c.estimation_early.values[k], e1 = c.estimation_late.values[k];
      const double whole = std::sqrt((2000.0 * e0 * e0 + 1001.0 * e1 * e1) / 3001.0);
      EXPECT_NEAR(c.estimation.values[k], whole, 1e-9 * (1.0 + whole));
    }
  }
}

TEST_F(Table2Reduced, SameNumbersOnOneThread) {
  Table2Options o = *options_;
  o.threads = 1;
  const Table2Result one = RunTable2Experiment(*log_, o);
  EXPECT_EQ(one.ToJson().at("cells").dump(), result_->ToJson().at("cells").dump());
  EXPECT_EQ(FormatCsv(one.ToCsv()), FormatCsv(result_->ToCsv()));
}

TEST(Table2Options, RejectsBadOptions) {
  Table2Options o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.gains = {Table2Gains::kTuned};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("tuning_spec"), std::string::npos);
  o = Table2Options();
  o.process_intensities = {-1.0};
  EXPECT_FALSE(o.IsValid(&why));
  o = Table2Options();
  o.window_split = 20.0;
  EXPECT_FALSE(o.IsValid(&why));
}

TEST(Table2Experiment, TunedGainsAreTunedPerTypeWithItsOwnModel) {
  const IdentLog log = ParseIdentLog(FormatCsv(ClosedLoopIdentLog(1)), "closed-loop log");
  Table2Options o;
  o.identify.max_iterations = 10;
  o.gains = {Table2Gains::kCommon, Table2Gains::kTuned};
  o.tuning_spec = std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml";
  o.tune_evaluations = 4;
  o.process_intensities = {0.0};
  o.measurement_intensities = {};
  o.seeds = 3;
  o.scenario.t_final = 2.5;
  o.threads = 2;
  const Table2Result r = RunTable2Experiment(log, o);
  ASSERT_EQ(r.tunings.size(), 3u);
  for (const Table2Tuning& t : r.tunings) {
    EXPECT_EQ(t.evaluations, 5) << FlsTypeToString(t.type);  // the initial point + 4
    EXPECT_LE(t.best_cost, t.initial_cost);
  }
  EXPECT_EQ(r.cells.size(), 6u);  // 2 gains modes x 1 intensity x 3 types
  EXPECT_NE(r.Find(Table2Gains::kTuned, NoiseKind::kProcess, 0.0, FlsType::kT3), nullptr);
  EXPECT_NE(r.FormatTable().find("tuned gains"), std::string::npos);
}

}  // namespace
}  // namespace t3tune
