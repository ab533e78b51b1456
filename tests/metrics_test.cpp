#include <gtest/gtest.h>

#include <cmath>

#include "t3tune/sim/metrics.hpp"

namespace t3tune {
namespace {

// Signals whose metrics are known in closed form, on a grid of N = 1000 periods of Ts = 0.01 (T = 10).
TEST(Metrics, ConstantSignals) {
  MetricsAccumulator acc(0.01);
  const double e[3] = {1.0, 2.0, 2.0};  // |e| = 3
  const double u[2] = {3.0, 4.0};       // |u| = 5
  for (int k = 0; k <= 1000; ++k) {
    acc.AddSample(e, 0.5, 0.25);
    if (k < 1000) acc.AddInput(u, k % 4 == 0);
  }
  const RolloutMetrics m = acc.Finish();
  EXPECT_DOUBLE_EQ(m.tracking_rmse, 3.0);
  EXPECT_DOUBLE_EQ(m.estimation_rmse, 0.25);
  EXPECT_NEAR(m.energy, 25.0 * 10.0, 1e-10);
  EXPECT_DOUBLE_EQ(m.peak_u, 5.0);
  EXPECT_DOUBLE_EQ(m.saturated_fraction, 0.25);
  EXPECT_DOUBLE_EQ(m.total_variation, 0.0);
  EXPECT_DOUBLE_EQ(m.final_error, 3.0);
  EXPECT_EQ(m.samples, 1001);
}

TEST(Metrics, SineAndSquareWave) {
  // e1 = sin(2 pi t / 10) sampled on [0, 10]: mean square over N+1 points = N/(2(N+1)) exactly
  // (the two end points are 0 and the interior samples of a full period average 1/2).
  const int n = 1000;
  const double ts = 0.01;
  MetricsAccumulator acc(ts);
  for (int k = 0; k <= n; ++k) {
    const double e[3] = {std::sin(2.0 * M_PI * k / n), 0.0, 0.0};
    acc.AddSample(e, 0.0, 0.0);
    // u1 a square wave +-1 switching every period: each step changes |u| by 2.
    const double u[2] = {k % 2 == 0 ? 1.0 : -1.0, 0.0};
    if (k < n) acc.AddInput(u, false);
  }
  const RolloutMetrics m = acc.Finish();
  EXPECT_NEAR(m.tracking_rmse, std::sqrt(0.5 * n / (n + 1.0)), 1e-12);
  EXPECT_DOUBLE_EQ(m.total_variation, 2.0 * (n - 1));
  EXPECT_NEAR(m.energy, 1.0 * n * ts, 1e-12);
  EXPECT_DOUBLE_EQ(m.peak_u, 1.0);
  EXPECT_NEAR(m.final_error, 0.0, 1e-12);
}

TEST(Metrics, DivergedCostsMoreThanAnyFiniteCost) {
  CostWeights w;
  w.w_energy = 0.1;
  RolloutMetrics m;
  m.tracking_rmse = 1.0;
  m.energy = 30.0;
  EXPECT_DOUBLE_EQ(RolloutCost(m, false, 10.0, 10.0, w), 4.0);
  m.energy = 1e300;
  EXPECT_DOUBLE_EQ(RolloutCost(m, false, 10.0, 10.0, w), w.max_finite_cost);
  const double late = RolloutCost(m, true, 9.0, 10.0, w), early = RolloutCost(m, true, 1.0, 10.0, w);
  EXPECT_GT(late, w.max_finite_cost);
  EXPECT_GT(early, late);
  EXPECT_TRUE(std::isfinite(early));
}

}  // namespace
}  // namespace t3tune
