#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "t3tune/sim/noise.hpp"

namespace t3tune {
namespace {

TEST(GaussianNoise, SameSeedSameSequenceDifferentSeedDiffers) {
  GaussianNoise a(42, 0.1), b(42, 0.1), c(43, 0.1);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.Next(), y = b.Next(), z = c.Next();
    EXPECT_EQ(x, y);
    differ += x != z;
  }
  EXPECT_EQ(differ, 1000);
  a.Reset(42, 0.1);
  b.Reset(42, 0.1);
  EXPECT_EQ(a.Next(), b.Next());
}

TEST(GaussianNoise, ZeroVarianceIsExactlyZero) {
  GaussianNoise n(7, 0.0);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(n.Next(), 0.0);
}

// Moments of 4e5 draws: mean within 5 standard errors, variance within 1 %, kurtosis of a normal (3).
TEST(GaussianNoise, MomentsMatchTheVariance) {
  const double variance = 0.05;
  GaussianNoise n(2024, variance);
  const int count = 400000;
  double s1 = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < count; ++i) {
    const double x = n.Next();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
  }
  const double mean = s1 / count, var = s2 / count - mean * mean, kurt = (s4 / count) / (var * var);
  EXPECT_LT(std::fabs(mean), 5.0 * std::sqrt(variance / count));
  EXPECT_NEAR(var / variance, 1.0, 0.01);
  EXPECT_NEAR(kurt, 3.0, 0.05);
}

}  // namespace
}  // namespace t3tune
