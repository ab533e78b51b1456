#include <gtest/gtest.h>

#include <cmath>

#include "t3tune/dynamics/chained_plant.hpp"

namespace t3tune {
namespace {

TEST(ChainedPlant, EnumNamesRoundTrip) {
  for (PlantFunction f : {PlantFunction::kCaseStudy, PlantFunction::kMild, PlantFunction::kZero}) {
    PlantFunction back;
    ASSERT_TRUE(StringToPlantFunction(PlantFunctionToString(f), &back));
    EXPECT_EQ(back, f);
  }
  for (Disturbance d : {Disturbance::kCaseStudy, Disturbance::kZero}) {
    Disturbance back;
    ASSERT_TRUE(StringToDisturbance(DisturbanceToString(d), &back));
    EXPECT_EQ(back, d);
  }
  PlantFunction f;
  EXPECT_FALSE(StringToPlantFunction("quadratic", &f));
}

TEST(ChainedPlant, CaseStudyValues) {
  ChainedPlant p;
  const double z[3] = {1.5, -2.0, 0.25};
  EXPECT_DOUBLE_EQ(p.F(z), 1.5 + 4.0 + 0.25);
  EXPECT_DOUBLE_EQ(p.D(5.0), 1.0);  // sin(0.1 pi 5) = sin(pi/2)
  EXPECT_NEAR(p.D(10.0), 0.0, 1e-15);
  const double u[2] = {0.5, -1.0};
  double dz[3];
  p.Derivative(z, u, 5.0, 0.125, dz);
  EXPECT_DOUBLE_EQ(dz[0], 0.5);
  EXPECT_DOUBLE_EQ(dz[1], -1.0);
  EXPECT_DOUBLE_EQ(dz[2], 5.75 + (-2.0) * 0.5 + 1.0 + 0.125);
}

// F(zd + e) - F(zd) from differences: equal to the direct difference where that is exact, and accurate where
// the direct difference loses digits (z3d ~ 7e3 at t = 10 s).
TEST(ChainedPlant, FDifferenceMatchesDirectDifference) {
  for (PlantFunction f : {PlantFunction::kCaseStudy, PlantFunction::kMild, PlantFunction::kZero}) {
    ChainedPlant p{f, Disturbance::kCaseStudy};
    const double zd[3] = {0.2, 0.5, 1.75};
    const double e[3] = {-0.75, 0.25, 0.5};
    const double z[3] = {zd[0] + e[0], zd[1] + e[1], zd[2] + e[2]};
    EXPECT_NEAR(p.FDifference(zd, e), p.F(z) - p.F(zd), 1e-14) << PlantFunctionToString(f);
  }
  ChainedPlant p;
  const double zd[3] = {0.2, 0.5, 7065.123456789};
  const double e[3] = {1e-9, -2e-9, 3e-9};
  // e1 + e2 (2 zd2 + e2) + e3 exactly, to rounding of small numbers.
  EXPECT_NEAR(p.FDifference(zd, e), 1e-9 - 2e-9 * (1.0 - 2e-9) + 3e-9, 1e-24);
}

}  // namespace
}  // namespace t3tune
