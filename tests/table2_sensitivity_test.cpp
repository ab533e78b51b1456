// The Table 2 sensitivity of docs/results.md (workflows/table2_sensitivity.hpp; the same numbers as
// `t3tune compare --sensitivity --seeds 10 --process-intensities 0,0.01 --measurement-intensities 1e-6`):
// fairness (each type identified on its own from the cell's log with the cell's options, checked against an
// independent identification), T1's documented means inside their 95 % intervals in every build, and in the
// documented build (documented_build.hpp: the nested T2 fit's local minimum depends on the last bits) every
// printed digit and the ranking claimed only where the paired Wilcoxon test is significant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "documented_build.hpp"
#include "t3tune/core/input_error.hpp"
#include "workflows/table2_sensitivity.hpp"

namespace t3tune {
namespace {

struct Documented {
  const char* cell;
  NoiseKind kind;
  double intensity;
  double t1_estimation, t1_estimation_ci, t2_estimation, t2_estimation_ci, t1_tracking, t1_tracking_ci;
  const char* ranking;  // T2 against T1 on the estimation RMSE (T3 ~ T2 in every row)
  const char* p_printed;  // the p-value of T2 vs T1 as docs/results.md prints it (%.2g)
};

// docs/results.md, "Table 2 per sensitivity cell".
const Documented kRows[] = {
    {"base", NoiseKind::kProcess, 0, 0.1981, 0.0719, 0.1127, 0.0255, 0.9841, 0.0331, "T2 < T1", "0.0039"},
    {"base", NoiseKind::kProcess, 0.01, 0.5238, 0.0633, 0.3972, 0.0269, 0.9766, 0.0433, "T2 < T1", "0.002"},
    {"base", NoiseKind::kMeasurement, 1e-06, 5.9606, 0.1619, 3.4496, 0.0694, 0.9804, 0.0336, "T2 < T1", "0.002"},
    {"3 x 3 MFs", NoiseKind::kProcess, 0, 0.1258, 0.0388, 0.1258, 0.0388, 0.9859, 0.0363, "T2 ~ T1", "1"},
    {"3 x 3 MFs", NoiseKind::kProcess, 0.01, 0.2486, 0.0246, 0.2486, 0.0246, 0.9815, 0.0464, "T2 ~ T1", "1"},
    {"3 x 3 MFs", NoiseKind::kMeasurement, 1e-06, 0.2261, 0.0182, 0.2261, 0.0182, 0.9931, 0.0362, "T2 ~ T1", "1"},
    {"7 x 7 MFs", NoiseKind::kProcess, 0, 0.3635, 0.2660, 0.3635, 0.2660, 1.0060, 0.0192, "T2 ~ T1", "1"},
    {"7 x 7 MFs", NoiseKind::kProcess, 0.01, 0.4729, 0.2313, 0.4729, 0.2313, 1.0022, 0.0378, "T2 ~ T1", "1"},
    {"7 x 7 MFs", NoiseKind::kMeasurement, 1e-06, 0.7192, 0.1874, 0.7192, 0.1874, 1.0128, 0.0189, "T2 ~ T1", "1"},
    {"Ts = 5 ms", NoiseKind::kProcess, 0, 0.1899, 0.0634, 0.1197, 0.0291, 0.9877, 0.0329, "T2 < T1", "0.02"},
    {"Ts = 5 ms", NoiseKind::kProcess, 0.01, 0.5692, 0.0549, 0.4313, 0.0287, 0.9851, 0.0435, "T2 < T1", "0.002"},
    {"Ts = 5 ms", NoiseKind::kMeasurement, 1e-06, 1.0677, 0.0548, 0.6526, 0.0222, 0.9822, 0.0345, "T2 < T1", "0.002"},
    {"Ts = 10 ms", NoiseKind::kProcess, 0, 0.1806, 0.0619, 0.1339, 0.0437, 0.9945, 0.0349, "T2 ~ T1", "0.19"},
    {"Ts = 10 ms", NoiseKind::kProcess, 0.01, 0.6204, 0.0562, 0.4704, 0.0173, 0.9866, 0.0511, "T2 < T1", "0.002"},
    {"Ts = 10 ms", NoiseKind::kMeasurement, 1e-06, 0.5314, 0.0233, 0.3333, 0.0177, 0.9903, 0.0351, "T2 < T1", "0.002"},
    {"e(0) x 0.5", NoiseKind::kProcess, 0, 0.6998, 0.0731, 0.2280, 0.0161, 0.8279, 0.0188, "T2 < T1", "0.002"},
    {"e(0) x 0.5", NoiseKind::kProcess, 0.01, 0.8362, 0.0784, 0.4388, 0.0285, 0.8236, 0.0303, "T2 < T1", "0.002"},
    {"e(0) x 0.5", NoiseKind::kMeasurement, 1e-06, 5.1628, 0.2741, 3.3491, 0.1199, 0.8163, 0.0197, "T2 < T1", "0.002"},
    {"e(0) x 2", NoiseKind::kProcess, 0, 0.4769, 0.0128, 1.0024, 0.0353, 1.5492, 0.0549, "T2 > T1", "0.002"},
    {"e(0) x 2", NoiseKind::kProcess, 0.01, 0.6393, 0.0208, 1.0501, 0.0338, 1.5353, 0.0656, "T2 > T1", "0.002"},
    {"e(0) x 2", NoiseKind::kMeasurement, 1e-06, 5.9511, 0.0654, 2.5171, 0.0827, 1.5442, 0.0543, "T2 < T1", "0.002"},
    {"plant mild", NoiseKind::kProcess, 0, 0.1386, 0.1062, 0.1386, 0.1062, 1.3332, 0.1007, "T2 ~ T1", "1"},
    {"plant mild", NoiseKind::kProcess, 0.01, 0.3495, 0.1306, 0.3495, 0.1306, 3.9580, 5.9755, "T2 ~ T1", "1"},
    {"plant mild", NoiseKind::kMeasurement, 1e-06, 0.3191, 0.0714, 0.3191, 0.0714, 1.3004, 0.0826, "T2 ~ T1", "1"},
};

int CellMfs(const std::string& cell) { return cell == "3 x 3 MFs" ? 3 : cell == "7 x 7 MFs" ? 7 : 5; }

TEST(Table2Sensitivity, EachTypeIdentifiedFromTheCellsLogAndTheDocumentedTable) {
  Table2SensitivityOptions o;  // the documented budget: 10 seeds, q in {0, 1e-2}, r = 1e-6, common gains
  o.base.threads = 2;
  const Table2Sensitivity r = RunTable2Sensitivity(o);
  ASSERT_EQ(r.cells.size(), Table2SensitivityCellNames().size());

  // Fairness: every type's model comes from its own identification with the cell's options (only the type
  // differs), and is a model of that type on the cell's grid.
  const FlsType types[] = {FlsType::kT1, FlsType::kT2, FlsType::kT3};
  for (const Table2SensitivityCell& c : r.cells) {
    SCOPED_TRACE(c.name);
    ASSERT_EQ(c.result.identifications.size(), 3u);
    const int n = CellMfs(c.name);
    for (int ti = 0; ti < 3; ++ti) {
      const Table2Identification& id = c.result.identifications[static_cast<size_t>(ti)];
      EXPECT_EQ(id.type, types[ti]);
      EXPECT_EQ(id.options.type, types[ti]);
      EXPECT_EQ(id.model.type, types[ti]);
      EXPECT_EQ(id.options.mfs, std::vector<int>{n});
      EXPECT_EQ(id.model.NumRules(), n * n);
      EXPECT_GT(id.iterations, 0);  // fitted, not derived
    }
  }
  // ... and identical to an independent identification from the same generated log (the 3 x 3 cell, cheapest;
  // the second plant's log for T1): the experiment hands each type what Identify gives for that type.
  {
    const IdentLog log = ParseIdentLog(FormatCsv(ClosedLoopIdentLog(o.log_seed)), "log");
    IdentifyOptions io = EstimatorIdentifyOptions(FlsType::kT3);
    io.mfs = {3};
    IdentifySummary summary;
    const FlsModel t3 = Identify(log, io, &summary);
    const FlsModel& used = r.Find("3 x 3 MFs")->result.identifications[2].model;
    EXPECT_EQ(used.upper_rules, t3.upper_rules);
    EXPECT_EQ(used.lower_rules, t3.lower_rules);
    ChainedPlant p;
    p.function = PlantFunction::kMild;
    const IdentLog mild = ParseIdentLog(FormatCsv(ClosedLoopIdentLog(o.log_seed, std::make_shared<BuiltinPlant>(p))), "mild");
    const FlsModel t1 = Identify(mild, EstimatorIdentifyOptions(FlsType::kT1), &summary);
    EXPECT_EQ(r.Find("plant mild")->result.identifications[0].model.upper_rules, t1.upper_rules);
    EXPECT_NE(t1.upper_rules, r.Find("base")->result.identifications[0].model.upper_rules);  // another log
  }

  const std::string not_documented = testing::WhyNotTheDocumentedBuild();
  if (not_documented.empty()) {
    // docs: with e(0) doubled and no noise, T1 also tracks better than T2 (1.55 vs 1.67).
    const Table2Result& e2 = r.Find("e(0) x 2")->result;
    EXPECT_NEAR(e2.Find(Table2Gains::kCommon, NoiseKind::kProcess, 0.0, FlsType::kT2)->tracking.summary.mean, 1.670, 5e-4);
  }
  if (!not_documented.empty()) std::printf("T2 / T3 numbers and rankings not compared: %s\n", not_documented.c_str());
  for (const Documented& d : kRows) {
    const Table2SensitivityCell* c = r.Find(d.cell);
    ASSERT_NE(c, nullptr) << d.cell;
    const std::string where = std::string(d.cell) + " " + NoiseKindToString(d.kind) + " " + std::to_string(d.intensity);
    const Table2Cell* t1 = c->result.Find(Table2Gains::kCommon, d.kind, d.intensity, FlsType::kT1);
    const Table2Cell* t2 = c->result.Find(Table2Gains::kCommon, d.kind, d.intensity, FlsType::kT2);
    const Table2Cell* t3 = c->result.Find(Table2Gains::kCommon, d.kind, d.intensity, FlsType::kT3);
    ASSERT_TRUE(t1 && t2 && t3) << where;
    EXPECT_EQ(t1->estimation.values.size(), 10u) << where;
    EXPECT_EQ(t1->diverged + t2->diverged + t3->diverged, 0) << where;
    // Distinct seeds: the per-seed values are not ten copies of one run.
    EXPECT_GT(t1->tracking.summary.half_width, 0.0) << where;
    EXPECT_NEAR(t1->estimation.summary.mean, d.t1_estimation, d.t1_estimation_ci) << where;
    EXPECT_NEAR(t1->tracking.summary.mean, d.t1_tracking, d.t1_tracking_ci) << where;
    EXPECT_TRUE(t2->compared && t3->compared) << where;
    if (!not_documented.empty()) continue;
    EXPECT_NEAR(t1->estimation.summary.mean, d.t1_estimation, 5e-5) << where;
    EXPECT_NEAR(t1->estimation.summary.half_width, d.t1_estimation_ci, 5e-5) << where;
    EXPECT_NEAR(t2->estimation.summary.mean, d.t2_estimation, 5e-5) << where;
    EXPECT_NEAR(t2->estimation.summary.half_width, d.t2_estimation_ci, 5e-5) << where;
    EXPECT_NEAR(t1->tracking.summary.mean, d.t1_tracking, 5e-5) << where;
    // The claim follows the test: significant (p < 0.05) with the sign of the mean difference, or "~".
    EXPECT_EQ(Table2RankingClaim(*t1, *t2, r.significance), d.ranking) << where;
    EXPECT_EQ(std::string(d.ranking) == "T2 ~ T1", !(t2->estimation_test.p_value < 0.05)) << where;
    char p[32];
    std::snprintf(p, sizeof p, "%.2g", t2->estimation_test.p_value);
    EXPECT_EQ(std::string(p), d.p_printed) << where;
    // The estimator type moves tracking by at most 0.14 (the largest at e(0) x 2).
    EXPECT_LE(std::fabs(t2->tracking.summary.mean - t1->tracking.summary.mean), 0.14) << where;
    // T3 keeps its T2 start in every cell (nested fit): the same model, p = 1, no claim.
    EXPECT_EQ(t3->estimation.summary.mean, t2->estimation.summary.mean) << where;
    EXPECT_EQ(Table2RankingClaim(*t2, *t3, r.significance), "T3 ~ T2") << where;
  }
}

TEST(Table2Sensitivity, BadOptionsAreRejectedBeforeAnyWork) {
  Table2SensitivityOptions o;
  o.cells = {"Ts = 2 ms"};
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("unknown sensitivity cell 'Ts = 2 ms'"), std::string::npos) << why;
  o.cells.clear();
  o.base.gains = {Table2Gains::kTuned};
  o.base.tuning_spec = "tuning/paper.yaml";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("common gains only"), std::string::npos) << why;
  EXPECT_THROW(RunTable2Sensitivity(o), InputError);
}

}  // namespace
}  // namespace t3tune
