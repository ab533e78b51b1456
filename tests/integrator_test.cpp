#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/sim/open_loop.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {
namespace {

// x' = x cos t, x(0) = 1 has x(t) = exp(sin t). RK4's global error is O(h^4): halving h divides it by ~16.
TEST(Rk4, FourthOrderOnAClosedFormProblem) {
  auto error_at_2 = [](int steps) {
    double x = 1.0;
    const double h = 2.0 / steps;
    for (int k = 0; k < steps; ++k) {
      Rk4Step<1>([](double t, const double* y, double* dy) { dy[0] = y[0] * std::cos(t); }, k * h, h, &x);
    }
    return std::fabs(x - std::exp(std::sin(2.0)));
  };
  const double e1 = error_at_2(20), e2 = error_at_2(40), e3 = error_at_2(80);
  EXPECT_NEAR(e1 / e2, 16.0, 1.0);
  EXPECT_NEAR(e2 / e3, 16.0, 0.5);
}

// Held inputs for the open-loop tests: piecewise constant, changing every 0.05 s.
void Inputs(double t_final, double step, std::vector<double>* t, std::vector<double>* u1, std::vector<double>* u2) {
  const int n = static_cast<int>(std::llround(t_final / step));
  for (int k = 0; k <= n; ++k) {
    t->push_back(k * step);
    u1->push_back(0.8 * std::sin(0.7 * k * step) - 0.2);
    u2->push_back(0.5 * std::cos(1.3 * k * step));
  }
}

// CVODE (adaptive, reinitialised at each sample) and RK4 (dt = 1e-3) agree to 1e-6 on the case study in open loop.
TEST(OpenLoop, CvodeAndRk4Agree) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  std::vector<double> t, u1, u2;
  Inputs(10.0, 0.05, &t, &u1, &u2);
  const double z0[3] = {1.0, 0.0, 1.0};
  OpenLoopOptions rk4;
  OpenLoopOptions cvode;
  cvode.integrator = Integrator::kCvode;
  const OpenLoopResult a = SimulateOpenLoop(plant, z0, t, u1, u2, rk4);
  const OpenLoopResult b = SimulateOpenLoop(plant, z0, t, u1, u2, cvode);
  ASSERT_TRUE(a.ok && b.ok) << a.reason << b.reason;
  ASSERT_EQ(a.z.size(), t.size());
  ASSERT_EQ(b.z.size(), t.size());
  double worst = 0.0;
  for (size_t k = 0; k < t.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::fabs(a.z[k][i] - b.z[k][i]) / std::max(1.0, std::fabs(a.z[k][i])));
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(std::fabs(a.z.back()[2]), 1e3);  // the open-loop z3 grows like e^t: a demanding comparison
  EXPECT_GT(b.rhs_evaluations, 0);
}

// Replay against an independent solution: with inputs held on [t_k, t_k+1), z1 and z2 are exactly linear and
// z3' = z3 + h(t) is linear, so z3(t_k+1) = e^H z3(t_k) + int_0^H e^(H-s) h(t_k + s) ds, the integral by
// 20-point Gauss-Legendre on each interval (h is smooth there, so this is exact to rounding).
TEST(OpenLoop, ReplayMatchesIndependentSolution) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  std::vector<double> t, u1, u2;
  Inputs(5.0, 0.1, &t, &u1, &u2);
  const double z0[3] = {1.0, 0.0, 1.0};
  OpenLoopOptions opt;
  opt.dt = 1e-3;
  const OpenLoopResult r = SimulateOpenLoop(plant, z0, t, u1, u2, opt);
  ASSERT_TRUE(r.ok);
  // Gauss-Legendre nodes on [-1, 1] by Newton iteration on P_20.
  const int n = 20;
  std::vector<double> x(n), w(n);
  for (int i = 0; i < n; ++i) {
    double r0 = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = r0;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * r0 * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double dp = n * (r0 * p1 - p0) / (r0 * r0 - 1.0);
      const double step = p1 / dp;
      r0 -= step;
      if (std::fabs(step) < 1e-16) {
        x[i] = r0;
        w[i] = 2.0 / ((1.0 - r0 * r0) * dp * dp);
        break;
      }
    }
  }
  double z1 = z0[0], z2 = z0[1], z3 = z0[2];
  double worst = 0.0;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const double H = t[k + 1] - t[k];
    auto h = [&](double s) {
      const double a = z1 + u1[k] * s, b = z2 + u2[k] * s;
      return a + b * b + b * u1[k] + std::sin(0.1 * M_PI * (t[k] + s));
    };
    double integral = 0.0;
    for (int i = 0; i < n; ++i) {
      const double s = 0.5 * H * (x[i] + 1.0);
      integral += 0.5 * H * w[i] * std::exp(H - s) * h(s);
    }
    z3 = std::exp(H) * z3 + integral;
    z1 += u1[k] * H;
    z2 += u2[k] * H;
    worst = std::max(worst, std::fabs(r.z[k + 1][0] - z1));
    worst = std::max(worst, std::fabs(r.z[k + 1][1] - z2));
    worst = std::max(worst, std::fabs(r.z[k + 1][2] - z3) / std::max(1.0, std::fabs(z3)));
  }
  EXPECT_LT(worst, 1e-11);
}

TEST(OpenLoop, RejectsBadArguments) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  const double z0[3] = {0, 0, 0};
  EXPECT_THROW(SimulateOpenLoop(plant, z0, {0.0, 1.0}, {0.0}, {0.0, 0.0}, OpenLoopOptions()), std::invalid_argument);
  EXPECT_THROW(SimulateOpenLoop(plant, z0, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, OpenLoopOptions()),
               std::invalid_argument);
}

}  // namespace
}  // namespace t3tune
