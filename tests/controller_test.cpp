#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "t3tune/control/controller.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerGains, TableIsConsistent) {
  const std::vector<GainInfo>& info = ControllerGainInfo();
  ASSERT_EQ(static_cast<int>(info.size()), kNumGains);
  ControllerGains g;
  for (int i = 0; i < kNumGains; ++i) {
    EXPECT_EQ(static_cast<int>(info[i].id), i);
    EXPECT_LE(info[i].lower, info[i].default_value) << info[i].name;
    EXPECT_GE(info[i].upper, info[i].default_value) << info[i].name;
    if (info[i].log_scale) {
      EXPECT_GT(info[i].lower, 0.0) << info[i].name;
    }
    GainId id;
    ASSERT_TRUE(StringToGainId(info[i].name, &id));
    EXPECT_EQ(id, info[i].id);
    EXPECT_EQ(g.Get(info[i].name), info[i].default_value);
  }
}

TEST(ControllerGains, SetGetByNameAndErrors) {
  ControllerGains g;
  g.Set("eta", 0.25);
  EXPECT_EQ(g.Get("eta"), 0.25);
  EXPECT_EQ(g[GainId::kEta], 0.25);
  EXPECT_EQ(ErrorOf([&] { g.Set("etta", 1.0); }), "unknown gain 'etta'");
  EXPECT_EQ(ErrorOf([&] { g.Get("x"); }), "unknown gain 'x'");
  EXPECT_EQ(ErrorOf([&] { g.Set("eta", -1.0); }), "gain 'eta' = -1 out of range [1e-06, 1000]");
  EXPECT_EQ(ErrorOf([&] { g.Set("s_over_m", 2.5); }), "gain 's_over_m' = 2.5 out of range [1.01, 2]");
  EXPECT_NE(ErrorOf([&] { g.Set("mu", std::nan("")); }), "");
  EXPECT_EQ(g.Get("eta"), 0.25);  // unchanged by the failed calls
}

TEST(ControllerConfig, PaperPresetIsTable1) {
  const ControllerConfig c = MakeControllerConfig(ControllerPreset::kPaper);
  EXPECT_EQ(c.gains[GainId::kEta], 0.1);
  EXPECT_EQ(c.gains[GainId::kEps], 0.001);
  EXPECT_EQ(c.gains[GainId::kMu], 0.1);
  EXPECT_EQ(c.gains[GainId::kDelta], 0.001);
  EXPECT_EQ(c.gains[GainId::kSOverM], 2.0);
  EXPECT_EQ(c.gains[GainId::kUc1Init], -5.0);
  EXPECT_EQ(c.gains[GainId::kUc2Init], -1.0);
  EXPECT_DOUBLE_EQ(c.gains[GainId::kL33] * c.gains[GainId::kL33], 5.0);  // P2
  EXPECT_TRUE(c.couple_u1);
  EXPECT_EQ(c.compensator_channel, CompensatorChannel::kU2);
  EXPECT_EQ(c.optimal_inputs, OptimalInputs::kU1);
  std::string why;
  EXPECT_TRUE(c.IsValid(&why)) << why;
  ControllerPreset p;
  ASSERT_TRUE(StringToControllerPreset("paper", &p));
  EXPECT_EQ(p, ControllerPreset::kPaper);
}

TEST(ControllerConfig, EstimatorInputsMustBeSignals) {
  ControllerConfig c;
  FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"e1", "speed"}, {{-1, 1}, {-1, 1}}, {3, 3});
  EXPECT_EQ(ErrorOf([&] { c.SetEstimatorModel(m); }),
            "estimator model: input 'speed' is not a controller signal (e1, e2, e3, z1, z2, z3, sigma1, sigma1_dot)");
}

ControllerInput SomeInput(double t) {
  ControllerInput in;
  in.t = t;
  in.ref.zd[0] = 0.1;
  in.ref.zd[1] = 0.3;
  in.ref.zd[2] = 2.0;
  in.ref.ud[0] = 0.6;
  in.ref.ud[1] = 0.4;
  in.z[0] = 0.9;
  in.z[1] = 0.2;
  in.z[2] = 2.7;
  return in;
}

// The optimal part alone realises paper (39): with v = 1/2 e^T P e, a + b u_op = -sqrt(a^2 + q b b^T).
TEST(Controller, SontagLawDecreasesTheClfAsPrinted) {
  ControllerConfig c;
  c.parts.compensator = c.parts.feedforward = c.parts.saturation = c.parts.estimator = false;
  c.gains.Set("b_reg", 1e-12);
  c.gains.Set("l21", 0.3);
  c.gains.Set("l31", -0.2);
  c.gains.Set("l32", 0.7);
  ControllerState st(c);
  ControllerWorkspace ws(c);
  const ControllerInput in = SomeInput(0.0);
  const ControllerOutput out = Step(c, in, &st, &ws);
  const double e[3] = {0.8, -0.1, 0.7};
  const ControllerGains& g = c.gains;
  const double L[3][3] = {{g[GainId::kL11], 0, 0}, {g[GainId::kL21], g[GainId::kL22], 0},
                          {g[GainId::kL31], g[GainId::kL32], g[GainId::kL33]}};
  double pe[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) pe[i] += L[i][k] * L[j][k] * e[j];
  const double a = pe[2] * (e[1] * in.ref.ud[0]);
  const double b1 = pe[0] + in.z[1] * pe[2], b2 = pe[1];
  const double q = g[GainId::kQ0] * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  EXPECT_NEAR(a + b1 * out.u_op[0] + b2 * out.u_op[1], -std::sqrt(a * a + q * (b1 * b1 + b2 * b2)), 1e-9);
  EXPECT_DOUBLE_EQ(out.u[0], out.u_op[0]);
}

// For a << 0 the textbook form (a + sqrt(a^2 + q bb)) / bb cancels; the library's form keeps the digits.
TEST(Controller, SontagWithoutCancellation) {
  ControllerConfig c;
  c.parts.compensator = c.parts.feedforward = c.parts.saturation = false;
  c.parts.adaptation = false;
  c.gains.Set("b_reg", 1e-12);
  c.gains.Set("q0", 1e-6);
  FlsModel m = DefaultEstimatorModel();
  for (double& w : m.upper_rules) w = -1e3;  // Delta_hat = -1000, so a = (Pe)_3 * (-1000) << 0
  m.lower_rules = m.upper_rules;
  c.SetEstimatorModel(m);
  ControllerState st(c);
  ControllerWorkspace ws(c);
  ControllerInput in = SomeInput(0.0);
  in.ref.ud[0] = 0.0;
  const ControllerOutput out = Step(c, in, &st, &ws);
  EXPECT_NEAR(out.fhat, -1e3, 1e-9);
  const long double e1 = 0.8L, e2 = -0.1L, e3 = 0.7L;
  const long double l11 = 0.5L, l22 = 5.0L, l33 = 3.0L;
  const long double pe1 = l11 * l11 * e1, pe2 = l22 * l22 * e2, pe3 = l33 * l33 * e3;
  const long double a = pe3 * -1000.0L, b1 = pe1 + 0.2L * pe3, b2 = pe2, bb = b1 * b1 + b2 * b2;
  const long double q = 1e-6L * (e1 * e1 + e2 * e2 + e3 * e3);
  const long double coef = q / (std::sqrt(a * a + q * bb) - a);  // exact identity, no cancellation
  EXPECT_NEAR(out.u_op[0] / static_cast<double>(-coef * b1), 1.0, 1e-12);
  EXPECT_NEAR(out.u_op[1] / static_cast<double>(-coef * b2), 1.0, 1e-12);
}

TEST(Controller, SaturationIsSymmetric) {
  ControllerConfig c;
  c.u_max = 0.05;
  ControllerState st(c);
  ControllerWorkspace ws(c);
  const ControllerOutput out = Step(c, SomeInput(0.0), &st, &ws);
  EXPECT_TRUE(out.saturated);
  EXPECT_LE(std::fabs(out.u[0]), 0.05);
  EXPECT_LE(std::fabs(out.u[1]), 0.05);
  EXPECT_EQ(std::fabs(out.u[0]), 0.05);
}

// Step is a pure function of (config, input, state): replaying the same inputs gives the same bits.
TEST(Controller, DeterministicAndResettable) {
  const ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  ControllerState a(c), b(c);
  ControllerWorkspace wa(c), wb(c);
  for (int k = 0; k < 200; ++k) {
    ControllerInput in = SomeInput(k * 1e-3);
    in.z[2] += 0.01 * std::sin(0.1 * k);
    const ControllerOutput oa = Step(c, in, &a, &wa), ob = Step(c, in, &b, &wb);
    ASSERT_EQ(oa.u[0], ob.u[0]);
    ASSERT_EQ(oa.u[1], ob.u[1]);
    ASSERT_EQ(oa.fhat, ob.fhat);
  }
  EXPECT_EQ(a.wbar, b.wbar);
  bool adapted = false;
  for (double w : a.wbar) adapted = adapted || w != 0.0;
  EXPECT_TRUE(adapted);
  a.Reset(c);
  for (double w : a.wbar) EXPECT_EQ(w, 0.0);
  EXPECT_FALSE(a.started);
}

// The prediction-error law learns a constant Delta: with the plant e3' = z2 (u1 - u1d) + e2 u1d + Delta
// simulated next to the controller (Euler, held inputs), Delta_hat converges to Delta.
TEST(Controller, PredictionErrorAdaptationLearnsAConstant) {
  ControllerConfig c;
  c.parts.optimal = c.parts.compensator = false;  // open loop: u = ud
  ControllerState st(c);
  ControllerWorkspace ws(c);
  const double delta = 0.7;
  double e3 = 0.3;
  ControllerOutput out;
  for (int k = 0; k < 3000; ++k) {
    ControllerInput in = SomeInput(k * c.ts);
    in.z[0] = in.ref.zd[0];
    in.z[1] = in.ref.zd[1];
    in.z[2] = in.ref.zd[2] + e3;
    out = Step(c, in, &st, &ws);
    e3 += c.ts * (in.z[1] * (out.u[0] - in.ref.ud[0]) + delta);
  }
  EXPECT_NEAR(out.fhat, delta, 1e-3);
}

}  // namespace
}  // namespace t3tune
