// Membership functions of docs/definitions.md#the-fuzzy-system and the power kernels behind them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <ceres/jet.h>

#include "t3tune/fuzzy/membership.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {
namespace {

// Golden values for an MF with c = 0.5, wu = 2, wl = 1, computed independently (Python float arithmetic:
// 1 - min(1, |x - c| / w) ** p). x = 2.5 and -1.5 are the upper support ends, x = 1.5 the lower one.
struct GoldenRow {
  double a, x, upper, lower;
};

const GoldenRow kGolden[] = {
    // a = 1: both triangles.
    {1.0, 0.5, 1.0, 1.0},
    {1.0, 1.0, 0.75, 0.5},
    {1.0, -0.25, 0.625, 0.25},
    {1.0, 1.25, 0.625, 0.25},
    {1.0, 1.5, 0.5, 0.0},
    {1.0, 2.0, 0.25, 0.0},
    {1.0, 2.5, 0.0, 0.0},
    {1.0, -1.5, 0.0, 0.0},
    {1.0, 3.0, 0.0, 0.0},
    // a = 0.5: U = 1 - du^2, L = 1 - sqrt(dl).
    {0.5, 0.5, 1.0, 1.0},
    {0.5, 1.0, 0.9375, 0.2928932188134524},
    {0.5, -0.25, 0.859375, 0.1339745962155614},
    {0.5, 1.5, 0.75, 0.0},
    {0.5, 2.0, 0.4375, 0.0},
    {0.5, 2.5, 0.0, 0.0},
    {0.5, 3.0, 0.0, 0.0},
    // a = 0.2: U = 1 - du^5, L = 1 - dl^0.2.
    {0.2, 0.5, 1.0, 1.0},
    {0.2, 1.0, 0.9990234375, 0.12944943670387588},
    {0.2, 1.25, 0.992584228515625, 0.05591248870509802},
    {0.2, 1.5, 0.96875, 0.0},
    {0.2, 2.0, 0.7626953125, 0.0},
    {0.2, -1.5, 0.0, 0.0},
    // a = 0.7: exponents 1/0.7 and 0.7 take the exp/log route.
    {0.7, 0.5, 1.0, 1.0},
    {0.7, 1.0, 0.8619888107907735, 0.38442779332754184},
    {0.7, -0.25, 0.7536949934838836, 0.1823962318229867},
    {0.7, 1.5, 0.6285014277157629, 0.0},
    {0.7, 2.0, 0.33699608856729035, 0.0},
    {0.7, 2.5, 0.0, 0.0},
};

TEST(Membership, GoldenValues) {
  for (const GoldenRow& g : kGolden) {
    SCOPED_TRACE(testing::Message() << "a = " << g.a << ", x = " << g.x);
    EXPECT_NEAR(UpperMembership(g.x, 0.5, 2.0, g.a), g.upper, 1e-15);
    EXPECT_NEAR(LowerMembership(g.x, 0.5, 1.0, g.a), g.lower, 1e-15);
  }
}

TEST(Membership, CentreIsExactlyOneAndSupportEndsExactlyZero) {
  for (double a : {1.0, 0.8, 0.5, 0.2, 0.05}) {
    EXPECT_EQ(UpperMembership(0.5, 0.5, 2.0, a), 1.0);
    EXPECT_EQ(LowerMembership(0.5, 0.5, 1.0, a), 1.0);
    EXPECT_EQ(UpperMembership(2.5, 0.5, 2.0, a), 0.0);
    EXPECT_EQ(UpperMembership(-1.5, 0.5, 2.0, a), 0.0);
    EXPECT_EQ(LowerMembership(1.5, 0.5, 1.0, a), 0.0);
    EXPECT_EQ(LowerMembership(-0.5, 0.5, 1.0, a), 0.0);
  }
}

TEST(Membership, NanAndInfinity) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(UpperMembership(nan, 0.5, 2.0, 0.7)));
  EXPECT_TRUE(std::isnan(LowerMembership(nan, 0.5, 1.0, 0.7)));
  EXPECT_TRUE(std::isnan(UpperMembership(nan, 0.5, 2.0, 1.0)));
  EXPECT_EQ(UpperMembership(inf, 0.5, 2.0, 0.7), 0.0);
  EXPECT_EQ(LowerMembership(-inf, 0.5, 1.0, 0.7), 0.0);
}

// For a < a': U_a >= U_a' and L_a <= L_a'; and L <= U whenever wl <= wu (the footprint nests).
TEST(Membership, FootprintNestsAcrossLevels) {
  const std::vector<double> levels = {0.05, 0.2, 0.4, 0.5, 0.7, 0.8, 0.95, 1.0};
  const double c = -0.3;
  for (double wl : {0.4, 1.0, 1.7}) {
    const double wu = 1.7;
    for (int k = 0; k <= 400; ++k) {
      const double x = -2.5 + 5.0 * k / 400.0;
      for (size_t i = 0; i < levels.size(); ++i) {
        const double a = levels[i];
        const double u = UpperMembership(x, c, wu, a), l = LowerMembership(x, c, wl, a);
        ASSERT_LE(l, u) << "x = " << x << ", a = " << a << ", wl = " << wl;
        ASSERT_GE(l, 0.0);
        ASSERT_LE(u, 1.0);
        if (i + 1 < levels.size()) {
          const double b = levels[i + 1];
          ASSERT_GE(u, UpperMembership(x, c, wu, b)) << "x = " << x << ", a = " << a << " < " << b;
          ASSERT_LE(l, LowerMembership(x, c, wl, b)) << "x = " << x << ", a = " << a << " < " << b;
        }
      }
    }
  }
}

// The default T3 levels' exponents: a for the lower footprint, 1/a for the upper one.
std::vector<double> DefaultLowerExponents() { return {0.2, 0.4, 0.5, 0.7, 0.8, 1.0}; }
std::vector<double> DefaultUpperExponents() {
  std::vector<double> upper;
  for (double a : DefaultLowerExponents()) upper.push_back(1.0 / a);
  return upper;
}

// The plan's routes (products, square roots, exp/log) against std::pow.
TEST(UnitPower, MatchesPowAcrossExponentsAndScales) {
  const std::vector<double> exponents = {0.05, 0.2, 0.25, 0.3,  0.4, 0.5,       0.7, 0.75, 0.8,
                                         1.0,  1.25, 1.0 / 0.7, 1.5, 2.0, 2.5, 3.0, 3.7, 5.0, 8.0, 9.0, 12.5, 20.0};
  const UnitPowerPlan plan(exponents);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> d = {1.0, 0.5, 1e-300, 5e-324, 0.999999999999, 1e-8};
  for (int k = 0; k < 200; ++k) d.push_back(u(rng));
  for (int k = 0; k < 50; ++k) d.push_back(std::pow(10.0, -300.0 * u(rng)));
  const int count = static_cast<int>(d.size());
  d.resize(static_cast<size_t>(PaddedCount(count)), 0.5);
  std::vector<double> scratch(static_cast<size_t>(UnitPowerScratchSize(plan, count)));
  std::vector<const double*> rows(exponents.size());
  const UnitPowerJob<double> job{&plan, d.data(), count, rows.data()};
  UnitPowers(&job, 1, scratch.data());
  for (size_t q = 0; q < exponents.size(); ++q) {
    for (int m = 0; m < count; ++m) {
      const double expected = std::pow(d[static_cast<size_t>(m)], exponents[q]);
      const double got = rows[q][m];
      // Relative 1e-14, or 1e-16 absolute: exp(p log d) loses relative accuracy as |p log d| grows (about
      // |p log d| * 1e-16), which only happens for powers far below what a membership 1 - d^p can resolve.
      EXPECT_NEAR(got, expected, std::max(1e-14 * expected, 1e-16))
          << "d = " << d[static_cast<size_t>(m)] << ", p = " << exponents[q];
    }
  }
}

TEST(UnitPower, ZeroGivesZeroWithZeroDerivative) {
  using Jet = ceres::Jet<double, 1>;
  for (double p : {0.2, 0.5, 1.0, 1.0 / 0.7, 2.0, 5.0}) {
    const Jet d(0.0, 0);
    const Jet r = UnitPower(d, p);
    EXPECT_EQ(r.a, 0.0);
    EXPECT_EQ(r.v[0], 0.0) << "p = " << p;
  }
  EXPECT_EQ(UnitPower(0.0, 0.2), 0.0);
}

TEST(UnitPower, JetDerivativeIsPTimesDToPMinusOne) {
  using Jet = ceres::Jet<double, 1>;
  for (double p : {0.2, 0.4, 0.5, 0.7, 1.0, 1.25, 1.0 / 0.7, 2.5, 5.0, 3.7}) {
    for (double d : {0.013, 0.4, 0.77, 0.999}) {
      const Jet r = UnitPower(Jet(d, 0), p);
      EXPECT_NEAR(r.a, std::pow(d, p), 1e-15);
      EXPECT_NEAR(r.v[0], p * std::pow(d, p - 1.0), 1e-12 * std::max(1.0, p * std::pow(d, p - 1.0)))
          << "p = " << p << ", d = " << d;
    }
  }
}

// The default T3 levels cost one log and at most two exps per distance and side: the point of the plan.
TEST(UnitPower, PlanReusesPowers) {
  const std::vector<double> lower = DefaultLowerExponents();
  const std::vector<double> upper = DefaultUpperExponents();
  EXPECT_LE(UnitPowerPlan(lower).NumExp(), 2);
  EXPECT_LE(UnitPowerPlan(upper).NumExp(), 2);
  EXPECT_TRUE(UnitPowerPlan({1.0}).IsIdentity());
  EXPECT_EQ(UnitPowerPlan({2.0, 3.0, 8.0, 0.5, 0.25}).NumExp(), 0);  // products and square roots only
}

// The double evaluator's direct route for the plan's exp ops (UnitPowSeries, the active backend's version)
// against std::pow: relative 2e-15 (18 ulp; measured at most 8) over (0, 1], subnormals included, and exactly
// 1 at d == 1.
TEST(UnitPowSeries, DirectPowerMatchesPow) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> d = {1.0, 0.5, 0.25, 1.0 - 0x1p-53, 0x1p-1022, 1e-310, 5e-324, 1e-300, 1e-8};
  for (int k = 0; k < 20000; ++k) d.push_back(u(rng));
  for (int k = 0; k < 4000; ++k) d.push_back(std::pow(10.0, -320.0 * u(rng)));
  const int n = static_cast<int>(d.size());
  d.resize(static_cast<size_t>(PaddedCount(n)), 0.5);
  std::vector<double> out(d.size());
  for (double p : {0.05, 0.2, 0.3, 3.0 / 7.0, 0.5, 0.7, 0.8, 0.99, 1.0 / 0.7, 1.7, 2.0}) {
    BatchPowSeries(UnitPowSeries(p), d.data(), n, out.data());
    EXPECT_EQ(out[0], 1.0) << "p = " << p;
    for (int i = 0; i < n; ++i) {
      const double x = d[static_cast<size_t>(i)];
      const double expected = std::pow(x, p);
      const double tolerance = expected < 0x1p-1022 ? 5e-324 : 2e-15 * expected;
      ASSERT_NEAR(out[static_cast<size_t>(i)], expected, tolerance) << "d = " << x << ", p = " << p;
    }
  }
}

// The default levels' exp ops (0.2 and 1/0.7) can take the direct route; an exponent above 2 cannot.
TEST(UnitPowSeries, UsableOnlyUpToTheSeriesBound) {
  const std::vector<double> lower = DefaultLowerExponents();
  const std::vector<double> upper = DefaultUpperExponents();
  EXPECT_TRUE(UnitPowerPlan(lower).SeriesUsable());
  EXPECT_TRUE(UnitPowerPlan(upper).SeriesUsable());
  EXPECT_FALSE(UnitPowerPlan({0.3, 1.0 / 0.3}).SeriesUsable());
  EXPECT_EQ(UnitPowerPlan(upper).series().size(), static_cast<size_t>(UnitPowerPlan(upper).NumExp()));
}

// The default levels' plans run as compiled programs (a change to the plan builder that loses the match
// would silently cost the evaluator ~20 ns); other plans run the interpreter.
TEST(UnitPowerPlan, DefaultLevelsMatchTheCompiledPrograms) {
  const std::vector<double> lower = DefaultLowerExponents();
  const std::vector<double> upper = DefaultUpperExponents();
  EXPECT_EQ(UnitPowerPlan(upper).program(), 0);
  EXPECT_EQ(UnitPowerPlan(lower).program(), 1);
  EXPECT_EQ(UnitPowerPlan({0.3, 0.6, 0.9}).program(), -1);
  EXPECT_EQ(UnitPowerPlan({1.0}).program(), -1);
}

// A compiled program and the interpreter give the same bits (the fixed-width path against whole rows).
TEST(UnitPowerPlan, CompiledProgramEqualsTheInterpreter) {
  const std::vector<double> lower = DefaultLowerExponents();
  const std::vector<double> upper = DefaultUpperExponents();
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.01, 1.0);
  for (const auto& exponents : {upper, lower}) {
    const UnitPowerPlan plan(exponents);
    ASSERT_GE(plan.program(), 0);
    constexpr int kWidth = kUnitPowerChunk;
    std::vector<double> fixed(static_cast<size_t>(plan.NumRows() * kWidth)), whole(fixed.size());
    for (int m = 0; m < kWidth; ++m) fixed[static_cast<size_t>(m)] = whole[static_cast<size_t>(m)] = u(rng);
    RunUnitPowerPlan<double, StdBatchMath, kWidth>(plan, fixed.data(), kWidth);  // the program
    RunUnitPowerPlan<double, StdBatchMath>(plan, whole.data(), kWidth);          // the interpreter
    for (int q = 0; q < plan.NumOutputs(); ++q) {
      for (int m = 0; m < kWidth; ++m) {
        const size_t i = static_cast<size_t>(plan.output_row()[static_cast<size_t>(q)] * kWidth + m);
        EXPECT_EQ(fixed[i], whole[i]) << "exponent " << exponents[static_cast<size_t>(q)];
      }
    }
  }
}

// The vectorised double batches against the C library (dispatched to AVX2/AVX-512 where the CPU has them).
TEST(BatchMath, LogAndExpWithinTwoUlp) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x = {1.0, 0.5, 2.0, 0x1p-1022, 0x1p-1030, 5e-324, 1e-300, 0.7071067811865476, 1.4142135623730951};
  for (int k = 0; k < 2000; ++k) x.push_back(std::pow(10.0, -320.0 * u(rng)));
  for (int k = 0; k < 2000; ++k) x.push_back(0.5 + u(rng));
  const int n = static_cast<int>(x.size());
  x.resize(static_cast<size_t>(PaddedCount(n)), 1.0);
  std::vector<double> out(x.size());
  BatchLog(x.data(), n, out.data());
  for (int i = 0; i < n; ++i) {
    const double expected = std::log(x[static_cast<size_t>(i)]);
    EXPECT_NEAR(out[static_cast<size_t>(i)], expected, 4.5e-16 * std::fabs(expected) + 1e-300) << "x = " << x[static_cast<size_t>(i)];
  }
  std::vector<double> e = {0.0, -1e-20, -0.5, -1.0, -700.0, -708.5, -740.0, -745.0, -746.0, -800.0, 1.0, 700.0};
  for (int k = 0; k < 3000; ++k) e.push_back(-745.0 * u(rng));
  const int ne = static_cast<int>(e.size());
  e.resize(static_cast<size_t>(PaddedCount(ne)), 0.0);
  std::vector<double> eo(e.size());
  BatchExp(e.data(), ne, eo.data());
  for (int i = 0; i < ne; ++i) {
    const double expected = std::exp(e[static_cast<size_t>(i)]);
    if (expected < 0x1p-1022) {  // subnormal results: absolute, within 1 unit of the smallest subnormal
      EXPECT_NEAR(eo[static_cast<size_t>(i)], expected, 5e-324) << "x = " << e[static_cast<size_t>(i)];
    } else {
      EXPECT_NEAR(eo[static_cast<size_t>(i)], expected, 4.5e-16 * expected) << "x = " << e[static_cast<size_t>(i)];
    }
  }
}

}  // namespace
}  // namespace t3tune
