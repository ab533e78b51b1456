// The optional laws of the controller (docs/controller.md): the compensator normalised by its input gain, the
// hold-manifold target and the stated Lyapunov property along trajectories (the hold_manifold preset's closed
// loop against the oracle benchmark, under measurement noise: hold_manifold_noise_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "t3tune/control/controller.hpp"
#include "t3tune/control/controller_interface.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/sim/rollout.hpp"
#include "t3tune/sim/trajectory.hpp"

namespace t3tune {
namespace {

// Only the compensator acts (u = u_c): the applied u_c shows what it was divided by.
ControllerConfig CompensatorOnly() {
  ControllerConfig c;
  c.parts.optimal = c.parts.feedforward = c.parts.saturation = c.parts.estimator = false;
  c.compensator_normalised = true;
  c.gains.Set("uc1_init", 0.6);
  return c;
}

double FirstCompensatorOutput(const ControllerConfig& c, double z2) {
  ControllerState st(c);
  ControllerWorkspace ws(c);
  ControllerInput in;
  in.z[1] = z2;
  const ControllerOutput out = Step(c, in, &st, &ws);
  return out.u[0];
}

// sigma1 = e3 on u1: the input gain is c1 + c3 z2 = z2; u_c = uc / z2 with |z2| kept >= uc_gain_guard = 0.1.
TEST(CompensatorNormalisation, DividesByTheInputGainWithAGuard) {
  const ControllerConfig c = CompensatorOnly();
  EXPECT_DOUBLE_EQ(FirstCompensatorOutput(c, 0.5), 0.6 / 0.5);    // 1.2
  EXPECT_DOUBLE_EQ(FirstCompensatorOutput(c, -2.0), 0.6 / -2.0);  // -0.3: the sign of the gain is kept
  EXPECT_DOUBLE_EQ(FirstCompensatorOutput(c, 0.02), 0.6 / 0.1);   // guard: 6
  EXPECT_DOUBLE_EQ(FirstCompensatorOutput(c, -0.05), 0.6 / -0.1); // guard, negative side: -6
  EXPECT_DOUBLE_EQ(FirstCompensatorOutput(c, 0.0), 0.6 / 0.1);    // gain 0 counts as +
  ControllerConfig plain = c;
  plain.compensator_normalised = false;
  EXPECT_DOUBLE_EQ(FirstCompensatorOutput(plain, 0.5), 0.6);      // not normalised: uc itself
  // u2 channel with couple_u1 and sigma1 = e2 + e3 (the paper's): gain c2 + c1 + c3 z2 = 1 + z2.
  ControllerConfig u2 = c;
  u2.compensator_channel = CompensatorChannel::kU2;
  u2.couple_u1 = true;
  u2.gains.Set("c2", 1.0);
  u2.gains.Set("uc2_init", 0.6);
  EXPECT_DOUBLE_EQ(FirstCompensatorOutput(u2, 0.5), 0.6 / 1.5);
  EXPECT_DOUBLE_EQ(FirstCompensatorOutput(u2, -0.95), 0.6 / 0.1);  // 1 + z2 = 0.05 < guard
}

// With the normalisation the compensator reaches sigma1' with gain 1: zeta = sigma1' - uc does not depend on z2.
TEST(CompensatorNormalisation, UnitGainIntoSigmaDot) {
  ControllerConfig c = CompensatorOnly();
  for (double z2 : {0.3, 0.7, 2.0}) {
    ControllerState st(c);
    ControllerWorkspace ws(c);
    ControllerInput in;
    in.z[1] = z2;
    Step(c, in, &st, &ws);                      // applies u1 = 0.6 / z2
    const ControllerOutput second = Step(c, in, &st, &ws);
    // model sigma1' = c3 (z2 v1 + e2 u1d + Delta_hat) with v1 = 0.6 / z2, everything else 0: exactly 0.6.
    EXPECT_NEAR(second.sigma1_dot, 0.6, 1e-15) << "z2 = " << z2;
  }
}

// e* is the minimum-norm zero of h0 + j . e: e = (1, 0, 1), u1d = 1, Delta_hat = 0, j = (1, 1 + 1, 1):
// h0 = 0 - (1 + 0 + 1) = -2, e* = 2 j / |j|^2 = (1, 2, 1) / 3, and h0 + j . e* = -2 + (1 + 4 + 1) / 3 = 0.
TEST(HoldManifoldTarget, MinimumNormZeroOfTheLinearModel) {
  ControllerConfig c;
  c.tracking_target = TrackingTarget::kHoldManifold;
  c.parts.estimator = false;
  ControllerState st(c);
  ControllerWorkspace ws(c);
  ControllerInput in;
  in.z[0] = 1.0;
  in.z[2] = 1.0;
  in.ref.ud[0] = 1.0;
  const ControllerOutput out = Step(c, in, &st, &ws);
  EXPECT_NEAR(out.e_target[0], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(out.e_target[1], 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(out.e_target[2], 1.0 / 3.0, 1e-15);
  // |e*| = sqrt(6) / 3 = 0.816; with hold_max = 0.5 it is scaled onto the sphere of radius 0.5.
  c.gains.Set("hold_max", 0.5);
  st.Reset(c);
  const ControllerOutput bounded = Step(c, in, &st, &ws);
  EXPECT_NEAR(std::hypot(bounded.e_target[0], bounded.e_target[1], bounded.e_target[2]), 0.5, 1e-15);
  EXPECT_NEAR(bounded.e_target[1] / bounded.e_target[0], 2.0, 1e-12);
  // The zero target leaves e* = 0.
  ControllerConfig zero;
  ControllerState st0(zero);
  EXPECT_EQ(Step(zero, in, &st0, &ws).e_target[1], 0.0);
}

// The stated property (docs/controller.md, "Stability argument"): with the drift model exact (here Delta = 0:
// F = 0, d = 0, estimator off), the compensator off and the input unsaturated, the optimal part gives
// V' = (a b_reg - r |b|^2) / (|b|^2 + b_reg) < 0 wherever |b|^2 >= b_reg or a <= 0. Along the closed loop,
// V = 1/2 e^T P e then decreases over every control period that starts in that region.
TEST(LyapunovProperty, VDecreasesAlongTrajectoriesWhereTheArgumentClaimsIt) {
  ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  c.parts.compensator = c.parts.estimator = false;
  Scenario s;
  ChainedPlant zero_plant;
  zero_plant.function = PlantFunction::kZero;
  zero_plant.disturbance = Disturbance::kZero;
  s.plant = std::make_shared<BuiltinPlant>(zero_plant);
  s.t_final = 5.0;
  FuzzySmcController controller(c);
  LoopWorkspace ws;
  Trajectory traj;
  ASSERT_FALSE(Simulate(&controller, s, &ws, &traj).diverged());
  const ControllerGains& g = c.gains;
  const double p11 = std::pow(g[GainId::kL11], 2), p22 = std::pow(g[GainId::kL22], 2);
  const double p33 = std::pow(g[GainId::kL33], 2);
  auto v = [&](const double* e) { return 0.5 * (p11 * e[0] * e[0] + p22 * e[1] * e[1] + p33 * e[2] * e[2]); };
  int claimed = 0, outside = 0;
  for (size_t k = 0; k + 1 < traj.rows.size(); ++k) {
    const TrajectoryRow& row = traj.rows[k];
    const double* e = row.e;
    const double pe1 = p11 * e[0], pe2 = p22 * e[1], pe3 = p33 * e[2];
    const double a = pe3 * e[1] * row.out.u_ff[0];  // (Pe)_3 (e2 u1d + Delta), Delta = 0
    const double b1 = pe1 + row.z[1] * pe3, bb = b1 * b1 + pe2 * pe2;
    if (row.out.saturated || v(e) < 1e-10) continue;
    if (bb >= g[GainId::kBReg] || a <= 0.0) {
      ++claimed;
      EXPECT_LT(v(traj.rows[k + 1].e), v(e)) << "t = " << row.t;
    } else {
      ++outside;
    }
  }
  // 863 steps are claimed; the others are near e = 0 where |b|^2 < b_reg and a > 0 (no claim) or V < 1e-10.
  EXPECT_GT(claimed, 800);
  std::printf("V decreasing on %d claimed steps; %d steps outside the region\n", claimed, outside);
}

}  // namespace
}  // namespace t3tune
