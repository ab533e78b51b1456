// The oracle benchmark (a controller given the true Delta): its target is on the hold manifold and minimal,
// and its measured tracking limits on the case study (the numbers docs/controller.md and docs/results.md
// state), within the stated tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <memory>

#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "workflows/oracle_benchmark.hpp"

namespace t3tune {
namespace {

TEST(OracleBenchmark, MinNormTargetHoldsE3AndIsMinimal) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  const CaseStudyReference reference;
  for (double t : {0.3, 2.0, 5.0, 7.5}) {
    double e[3], zd[3], ud[2];
    const double s[1] = {0.0};
    reference.Kinematics(t, s, zd, ud);
    OracleTargetAt(OracleTarget::kMinNorm, plant, true, t, zd, ud, e);
    // h(e) = Delta(e) + e2 u1d = e1 + e2 (2 zd2 + e2) + e3 + d + e2 u1d = 0 (written out for F = z1 + z2^2 + z3).
    const double c = 2.0 * zd[1] + ud[0];
    const double h = e[0] + e[1] * (c + e[1]) + e[2] + std::sin(0.1 * M_PI * t);
    EXPECT_NEAR(h, 0.0, 1e-6) << t;
    // Lagrange condition of min |e|^2 s.t. h = 0: e parallel to grad h = (1, c + 2 e2, 1).
    const double g[3] = {1.0, c + 2.0 * e[1], 1.0};
    const double cross[3] = {e[1] * g[2] - e[2] * g[1], e[2] * g[0] - e[0] * g[2], e[0] * g[1] - e[1] * g[0]};
    EXPECT_NEAR(std::hypot(cross[0], std::hypot(cross[1], cross[2])), 0.0, 1e-6) << t;
    // At t = 5 s (d = 1, c = 1 - e^-10 + e^-25): e1 = e3 = l, e2 = l c / (1 - 2 l) with 2 l + e2 (c + e2) = -1;
    // bisection on l gives l = -0.4125355, e2 = -0.2260278 (|e| = 0.6257 > 1/sqrt 3: the e2^2 term of F).
    if (t == 5.0) {
      EXPECT_NEAR(e[0], -0.4125355146, 1e-7);
      EXPECT_NEAR(e[1], -0.2260277978, 1e-7);
      EXPECT_NEAR(e[2], -0.4125355146, 1e-7);
    }
  }
  double spread[3], zd[3], ud[2];
  const double s[1] = {0.0};
  reference.Kinematics(5.0, s, zd, ud);
  OracleTargetAt(OracleTarget::kSpread, plant, true, 5.0, zd, ud, spread);
  EXPECT_DOUBLE_EQ(spread[0], -1.0 / 3.0);
}

TEST(OracleBenchmark, CaseStudyTrackingLimits) {
  // Case study: e(0) = [1, 0, 1], no noise, T = 10 s, Ts = dt = 1 ms, RK4, |u| <= 10, the default preset's
  // P, q0, b_reg. Measured values (docs/controller.md), tolerance 0.01.
  struct Row {
    OracleTarget target;
    bool disturbance;
    double rmse, late;
    bool best = false;  // BestOracleOptions' gains instead of the default preset's
  };
  const Row rows[] = {{OracleTarget::kZero, true, 0.992, 0.827},
                      {OracleTarget::kSpread, true, 0.806, 0.503},
                      {OracleTarget::kMinNorm, true, 0.804, 0.490},
                      {OracleTarget::kMinNorm, false, 0.602, 0.034},
                      {OracleTarget::kMinNorm, true, 0.789, 0.492, true}};
  for (const Row& row : rows) {
    Scenario s;
    if (!row.disturbance) s.plant = std::make_shared<BuiltinPlant>(ChainedPlant{PlantFunction::kCaseStudy, Disturbance::kZero});
    OracleOptions o = row.best ? BestOracleOptions() : OracleOptions();
    o.target = row.target;
    const OracleResult r = RunOracle(s, o);
    std::printf("oracle %-8s d %s: tracking RMSE %.4f, over t >= 2 s %.4f (target alone %.4f), TV %.0f\n",
                OracleTargetToString(row.target), row.disturbance ? "on " : "off", r.metrics.tracking_rmse,
                r.tracking_rmse_late, r.target_rmse_late, r.metrics.total_variation);
    EXPECT_FALSE(r.diverged);
    EXPECT_NEAR(r.metrics.tracking_rmse, row.rmse, 0.01) << OracleTargetToString(row.target);
    EXPECT_NEAR(r.tracking_rmse_late, row.late, 0.01) << OracleTargetToString(row.target);
    EXPECT_LE(r.metrics.peak_u, 10.0 * std::sqrt(2.0) + 1e-12);
    // The min-norm target lies on the hold manifold, and the oracle holds it after the transient: the late
    // RMSE stays within 0.05 of the target's own RMS. (The spread-out target is off the manifold by the e2^2
    // term, so it is not held as closely.)
    if (row.target == OracleTarget::kMinNorm) {
      EXPECT_LT(r.tracking_rmse_late, r.target_rmse_late + 0.05);
    }
    // The best oracle does not chatter (total variation of u 20, the default preset's is 26).
    if (row.best) {
      EXPECT_LT(r.metrics.total_variation, 30.0);
    }
  }
}

}  // namespace
}  // namespace t3tune
