// The Table 2 numbers docs/results.md states (common gains, 20 seeds, T = 10 s; `t3tune compare`), re-measured
// on the documented cells: each re-run cell mean lies inside the documented 95 % interval (and equals the
// documented mean to its 4 printed digits), and a ranking is asserted only where the paired Wilcoxon test is
// significant (p < 0.05); where it is not, the test asserts that it is not.
#include <gtest/gtest.h>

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
    {NoiseKind::kProcess, 0.0, FlsType::kT2, 0.2193, 0.0562, 1.0117, 0.0229},
    {NoiseKind::kProcess, 0.0, FlsType::kT3, 0.1938, 0.0472, 1.0029, 0.0202},
    {NoiseKind::kProcess, 0.1, FlsType::kT1, 2.0875, 0.0675, 1.0314, 0.0570},
    {NoiseKind::kProcess, 0.1, FlsType::kT2, 1.1737, 0.1452, 1.0609, 0.0660},
    {NoiseKind::kProcess, 0.1, FlsType::kT3, 1.0406, 0.0505, 1.0418, 0.0582},
    {NoiseKind::kMeasurement, 1e-6, FlsType::kT1, 6.0019, 0.0789, 0.9997, 0.0195},
    {NoiseKind::kMeasurement, 1e-6, FlsType::kT2, 0.4702, 0.0251, 1.0185, 0.0226},
    {NoiseKind::kMeasurement, 1e-6, FlsType::kT3, 0.5913, 0.0230, 1.0062, 0.0203},
};

TEST(Table2DocumentedNumbers, CellsRankingsAndSignificance) {
  const IdentLog log = ParseIdentLog(FormatCsv(ClosedLoopIdentLog(1)), "closed-loop log");
  Table2Options o;  // the documented run's options, on the documented cells only (cells are independent)
  o.process_intensities = {0.0, 0.1};
  o.measurement_intensities = {1e-6};
  o.threads = 2;
  const Table2Result r = RunTable2Experiment(log, o);
  for (const Documented& d : kRows) {
    const Table2Cell* c = r.Find(Table2Gains::kCommon, d.kind, d.intensity, d.type);
    ASSERT_NE(c, nullptr);
    const std::string where = std::string(NoiseKindToString(d.kind)) + " " + std::to_string(d.intensity) + " " +
                              FlsTypeToString(d.type);
    EXPECT_EQ(c->estimation.values.size(), 20u);
    EXPECT_NEAR(c->estimation.summary.mean, d.estimation_mean, d.estimation_ci) << where;
    EXPECT_NEAR(c->estimation.summary.mean, d.estimation_mean, 5e-5) << where;
    EXPECT_NEAR(c->estimation.summary.half_width, d.estimation_ci, 5e-5) << where;
    EXPECT_NEAR(c->tracking.summary.mean, d.tracking_mean, 5e-5) << where;
    EXPECT_NEAR(c->tracking.summary.half_width, d.tracking_ci, 5e-5) << where;
    EXPECT_EQ(c->diverged, 0) << where;
  }
  auto cell = [&](NoiseKind k, double q, FlsType t) { return r.Find(Table2Gains::kCommon, k, q, t); };
  // No noise: T1, T2, T3 do not differ significantly in estimation (p 0.26 for T2 vs T1, 0.60 for T3 vs T2).
  EXPECT_GT(cell(NoiseKind::kProcess, 0.0, FlsType::kT2)->estimation_test.p_value, 0.05);
  EXPECT_GT(cell(NoiseKind::kProcess, 0.0, FlsType::kT3)->estimation_test.p_value, 0.05);
  // Process noise q = 0.1 (reading (b) of the paper's 0.1): T3 < T2 < T1, both steps significant.
  const Table2Cell* p1 = cell(NoiseKind::kProcess, 0.1, FlsType::kT1);
  const Table2Cell* p2 = cell(NoiseKind::kProcess, 0.1, FlsType::kT2);
  const Table2Cell* p3 = cell(NoiseKind::kProcess, 0.1, FlsType::kT3);
  EXPECT_LT(p2->estimation_test.p_value, 0.05);
  EXPECT_LT(p3->estimation_test.p_value, 0.05);
  EXPECT_LT(p3->estimation.summary.mean, p2->estimation.summary.mean);
  EXPECT_LT(p2->estimation.summary.mean, p1->estimation.summary.mean);
  // Measurement noise r = 1e-6: T2 best; T2 < T1 and T2 < T3, both significant.
  const Table2Cell* m1 = cell(NoiseKind::kMeasurement, 1e-6, FlsType::kT1);
  const Table2Cell* m2 = cell(NoiseKind::kMeasurement, 1e-6, FlsType::kT2);
  const Table2Cell* m3 = cell(NoiseKind::kMeasurement, 1e-6, FlsType::kT3);
  EXPECT_LT(m2->estimation_test.p_value, 0.05);
  EXPECT_LT(m3->estimation_test.p_value, 0.05);
  EXPECT_LT(m2->estimation.summary.mean, m1->estimation.summary.mean);
  EXPECT_LT(m2->estimation.summary.mean, m3->estimation.summary.mean);
  // After the first 2 s the estimate 0 is better than every identified FLS without noise (the e1 term of F
  // cancels most of d on the tracked trajectory; docs/results.md).
  for (FlsType t : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    const Table2Cell* c = cell(NoiseKind::kProcess, 0.0, t);
    EXPECT_LT(c->trivial_late.summary.mean, c->estimation_late.summary.mean) << FlsTypeToString(t);
  }
}

}  // namespace
}  // namespace t3tune
