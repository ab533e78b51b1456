// The Table 2 numbers docs/results.md states (common gains, 20 seeds, T = 10 s; `t3tune compare`), re-measured
// on the documented cells: each re-run cell mean lies inside the documented 95 % interval (and equals the
// documented mean to its 4 printed digits), and a ranking is asserted only where the paired Wilcoxon test is
// significant (p < 0.05); where it is not, the test asserts that it is not. The printed digits and the T2
// results are asserted in the build that produced them only (documented_build.hpp; below for T2).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "documented_build.hpp"
#include "workflows/table2_experiment.hpp"

namespace t3tune {
namespace {

struct Documented {
  NoiseKind kind;
  double intensity;
  FlsType type;
  double estimation_mean, estimation_ci, tracking_mean, tracking_ci;
};

// docs/results.md, "Table 2 in closed loop" (common gains).
const Documented kRows[] = {
    {NoiseKind::kProcess, 0.0, FlsType::kT1, 0.1698, 0.0365, 1.0029, 0.0193},
    {NoiseKind::kProcess, 0.0, FlsType::kT2, 0.1146, 0.0266, 1.0077, 0.0196},
    {NoiseKind::kProcess, 0.0, FlsType::kT3, 0.1146, 0.0266, 1.0077, 0.0196},
    {NoiseKind::kProcess, 0.1, FlsType::kT1, 2.0875, 0.0675, 1.0314, 0.0570},
    {NoiseKind::kProcess, 0.1, FlsType::kT2, 1.4566, 0.0703, 1.0377, 0.0624},
    {NoiseKind::kProcess, 0.1, FlsType::kT3, 1.4566, 0.0703, 1.0377, 0.0624},
    {NoiseKind::kMeasurement, 1e-6, FlsType::kT1, 6.0019, 0.0789, 0.9997, 0.0195},
    {NoiseKind::kMeasurement, 1e-6, FlsType::kT2, 3.4498, 0.0369, 1.0068, 0.0196},
    {NoiseKind::kMeasurement, 1e-6, FlsType::kT3, 3.4498, 0.0369, 1.0068, 0.0196},
};

TEST(Table2DocumentedNumbers, CellsRankingsAndSignificance) {
  const IdentLog log = ParseIdentLog(FormatCsv(ClosedLoopIdentLog(1)), "closed-loop log");
  Table2Options o;  // the documented run's options, on the documented cells only (cells are independent)
  o.process_intensities = {0.0, 0.1};
  o.measurement_intensities = {1e-6};
  o.threads = 2;
  const Table2Result r = RunTable2Experiment(log, o);
  // In every build: 20 seeds per cell, none diverged, the tracking means and T1's estimation means inside the
  // documented 95 % intervals, and T3 the same model as T2 (its nested fit keeps its T2 start: p = 1). The T2
  // fit (Ceres from the fitted T1) is not robust to the last bits: with other bits it ends in another local
  // minimum (measured with the evaluator's earlier portable roundings: T2 estimation mean 0.2013 instead of
  // 0.1146 without noise, 1.5993 instead of 3.4498 at measurement noise 1e-6), so T2's numbers and the
  // rankings that rest on them are asserted in the documented build only (documented_build.hpp).
  const std::string not_documented = testing::WhyNotTheDocumentedBuild();
  if (!not_documented.empty()) std::printf("T2 / T3 estimation and printed digits not compared: %s\n", not_documented.c_str());
  for (const Documented& d : kRows) {
    const Table2Cell* c = r.Find(Table2Gains::kCommon, d.kind, d.intensity, d.type);
    ASSERT_NE(c, nullptr);
    const std::string where = std::string(NoiseKindToString(d.kind)) + " " + std::to_string(d.intensity) + " " +
                              FlsTypeToString(d.type);
    EXPECT_EQ(c->estimation.values.size(), 20u);
    EXPECT_EQ(c->diverged, 0) << where;
    EXPECT_NEAR(c->tracking.summary.mean, d.tracking_mean, d.tracking_ci) << where;
    if (d.type == FlsType::kT1 || not_documented.empty()) {
      EXPECT_NEAR(c->estimation.summary.mean, d.estimation_mean, d.estimation_ci) << where;
    }
    if (not_documented.empty()) {
      EXPECT_NEAR(c->estimation.summary.mean, d.estimation_mean, 5e-5) << where;
      EXPECT_NEAR(c->estimation.summary.half_width, d.estimation_ci, 5e-5) << where;
      EXPECT_NEAR(c->tracking.summary.mean, d.tracking_mean, 5e-5) << where;
      EXPECT_NEAR(c->tracking.summary.half_width, d.tracking_ci, 5e-5) << where;
    }
  }
  auto cell = [&](NoiseKind k, double q, FlsType t) { return r.Find(Table2Gains::kCommon, k, q, t); };
  // Identification is nested (T2 starts from the fitted T1, T3 from the fitted T2, each keeping the better of
  // its fit and its start): on this log the T3 stage keeps its T2 start, so T3 and T2 are the same model and
  // their paired test is p = 1. In the documented build T2 is better than T1 in every cell, significantly.
  for (const auto& [kind, q] : {std::pair<NoiseKind, double>{NoiseKind::kProcess, 0.0}, {NoiseKind::kProcess, 0.1},
                                 {NoiseKind::kMeasurement, 1e-6}}) {
    const Table2Cell* c1 = cell(kind, q, FlsType::kT1);
    const Table2Cell* c2 = cell(kind, q, FlsType::kT2);
    const Table2Cell* c3 = cell(kind, q, FlsType::kT3);
    EXPECT_EQ(c3->estimation.summary.mean, c2->estimation.summary.mean) << q;
    EXPECT_GT(c3->estimation_test.p_value, 0.05) << q;
    if (not_documented.empty()) {
      EXPECT_LT(c2->estimation_test.p_value, 0.05) << q;
      EXPECT_LT(c2->estimation.summary.mean, c1->estimation.summary.mean) << q;
    }
  }
  // After the first 2 s without noise the estimate 0 beats T1 (the e1 term of F cancels most of d on the tracked
  // trajectory), but not the nested T2 / T3 (docs/results.md).
  const Table2Cell* t1 = cell(NoiseKind::kProcess, 0.0, FlsType::kT1);
  const Table2Cell* t2 = cell(NoiseKind::kProcess, 0.0, FlsType::kT2);
  EXPECT_LT(t1->trivial_late.summary.mean, t1->estimation_late.summary.mean);
  if (not_documented.empty()) {
    EXPECT_GT(t2->trivial_late.summary.mean, t2->estimation_late.summary.mean);
  }
}

}  // namespace
}  // namespace t3tune
