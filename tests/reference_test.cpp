#include <gtest/gtest.h>

#include <cmath>

#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/sim/error_dynamics.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {
namespace {

TEST(Reference, ClosedFormsSatisfyTheirOdes) {
  EXPECT_EQ(CaseStudyReference::Z1d(0.0), 0.0);
  EXPECT_EQ(CaseStudyReference::Z2d(0.0), 0.0);
  EXPECT_EQ(CaseStudyReference::CaseStudyZ3d(0.0), 0.0);
  const UnknownDynamics& plant = *CaseStudyPlant();
  for (double t : {0.05, 0.5, 2.0, 9.0}) {
    const double h = 1e-5;
    // Central differences (error ~ h^2 f''') against the right-hand sides.
    EXPECT_NEAR((CaseStudyReference::Z1d(t + h) - CaseStudyReference::Z1d(t - h)) / (2 * h), CaseStudyReference::U1d(t), 1e-9);
    EXPECT_NEAR((CaseStudyReference::Z2d(t + h) - CaseStudyReference::Z2d(t - h)) / (2 * h), CaseStudyReference::U2d(t), 1e-9);
    const double z3d = CaseStudyReference::CaseStudyZ3d(t);
    const double slope = (CaseStudyReference::CaseStudyZ3d(t + h) - CaseStudyReference::CaseStudyZ3d(t - h)) / (2 * h);
    EXPECT_NEAR(slope / CaseStudyReferencePtr()->Sample(t, &z3d, plant).zd_dot[2], 1.0, 1e-8) << t;
  }
  // SPEC section 1: z3d grows like 0.32 e^t, about 7e3 at t = 10 s.
  EXPECT_NEAR(CaseStudyReference::CaseStudyZ3d(10.0) / std::exp(10.0), 0.3208, 1e-4);
}

// z3d integrated alongside the error state (x[3]) keeps ~12 significant digits at t = 10 s.
TEST(Reference, IntegratedZ3dMatchesClosedForm) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  const ErrorDynamics dynamics(plant, *CaseStudyReferencePtr());
  double x[4] = {0.0, 0.0, 0.0, 0.0};
  const double u[2] = {0.0, 0.0};
  const double h = 1e-3;
  for (int k = 0; k < 10000; ++k) {
    Rk4Step<4>([&](double t, const double* y, double* dy) { dynamics(t, y, u, 0.0, dy); }, k * h, h, x);
  }
  const double exact = CaseStudyReference::CaseStudyZ3d(10.0);
  EXPECT_NEAR(x[3] / exact, 1.0, 1e-11);
}

TEST(Reference, SampleIsConsistent) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  const double t = 0.3, z3d = CaseStudyReference::CaseStudyZ3d(t);
  const ReferenceSample r = CaseStudyReferencePtr()->Sample(t, &z3d, plant);
  EXPECT_DOUBLE_EQ(r.ud[0], std::exp(-1.5));
  EXPECT_DOUBLE_EQ(r.ud[1], std::exp(-0.6));
  EXPECT_DOUBLE_EQ(r.ud_dot[0], -5.0 * r.ud[0]);
  EXPECT_DOUBLE_EQ(r.ud_dot[1], -2.0 * r.ud[1]);
  EXPECT_DOUBLE_EQ(r.zd_dot[0], r.ud[0]);
  EXPECT_DOUBLE_EQ(r.zd_dot[1], r.ud[1]);
  EXPECT_DOUBLE_EQ(r.zd[2], z3d);
  // zd3' = F(zd) + zd2 u1d
  EXPECT_DOUBLE_EQ(r.zd_dot[2], r.zd[0] + r.zd[1] * r.zd[1] + r.zd[2] + r.zd[1] * r.ud[0]);
}

}  // namespace
}  // namespace t3tune
