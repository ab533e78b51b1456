#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "t3tune/tune/aggregate.hpp"

namespace t3tune {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ScenarioOutcome Out(double cost, bool diverged = false, double progress = 0.0) {
  ScenarioOutcome o;
  o.cost = cost;
  o.diverged = diverged;
  o.progress = progress;
  return o;
}

TEST(TuneAggregate, PenaltyGoldenValues) {
  const double p = 1e6;
  struct Row {
    ScenarioOutcome outcome;
    double expected;
  } rows[] = {
      {Out(3.25), 3.25},                    // finite costs pass through
      {Out(-1.0), -1.0},                    // negative is allowed (a problem may offset)
      {Out(1e7), 1e6},                      // finite but above the penalty: clamped to it
      {Out(0.5, true, 0.0), 2e6},           // diverged at once: 2 * penalty
      {Out(0.5, true, 1.0), 1.5e6},         // diverged at the very end: 1.5 * penalty
      {Out(0.5, true, 0.5), 1.75e6},        // half way
      {Out(0.5, true, 7.0), 1.5e6},         // progress clamped to [0, 1]
      {Out(0.5, true, -3.0), 2e6},
      {Out(0.5, true, kNaN), 2e6},          // NaN progress counts as 0
      {Out(kNaN), 2e6},                     // NaN cost counts as diverged
      {Out(kInf), 2e6},
      {Out(-kInf), 2e6},
  };
  for (const Row& r : rows) {
    const double c = PenalizedScenarioCost(r.outcome, p);
    EXPECT_EQ(c, r.expected) << "cost " << r.outcome.cost << " diverged " << r.outcome.diverged << " progress "
                             << r.outcome.progress;
    EXPECT_TRUE(std::isfinite(c));
  }
  // Every diverged value is strictly above the largest finite one.
  EXPECT_GT(PenalizedScenarioCost(Out(0, true, 1.0), p), PenalizedScenarioCost(Out(1e300), p));
}

TEST(TuneAggregate, MeanAndQuantilesMatchNumpy) {
  const std::vector<double> c = {10.0, 1.0, 3.0, 2.0};  // unsorted on purpose
  EXPECT_EQ(AggregateCosts(c, TuneAggregate::kMean, 0.0), 4.0);
  // numpy.quantile([1, 2, 3, 10], q) (linear, type 7): 0 -> 1, 0.5 -> 2.5, 0.9 -> 7.9, 1 -> 10.
  EXPECT_EQ(AggregateCosts(c, TuneAggregate::kQuantile, 0.0), 1.0);
  EXPECT_EQ(AggregateCosts(c, TuneAggregate::kQuantile, 0.5), 2.5);
  EXPECT_NEAR(AggregateCosts(c, TuneAggregate::kQuantile, 0.9), 7.9, 1e-14);
  EXPECT_EQ(AggregateCosts(c, TuneAggregate::kQuantile, 1.0), 10.0);
  EXPECT_EQ(AggregateCosts({5.0}, TuneAggregate::kQuantile, 0.9), 5.0);
  EXPECT_THROW(AggregateCosts({}, TuneAggregate::kMean, 0.0), std::invalid_argument);
}

TEST(TuneAggregate, MeanSumsInScenarioOrder) {
  // 1e16 + 1 - 1e16 depends on the order of the sum; the contract is scenario order.
  const std::vector<double> c = {1e16, 1.0, -1e16, 1.0};
  EXPECT_EQ(AggregateCosts(c, TuneAggregate::kMean, 0.0), (((1e16 + 1.0) - 1e16) + 1.0) / 4.0);
}

TEST(TuneAggregate, NamesRoundTrip) {
  for (TuneAggregate a : {TuneAggregate::kMean, TuneAggregate::kQuantile}) {
    TuneAggregate b;
    ASSERT_TRUE(StringToTuneAggregate(TuneAggregateToString(a), &b));
    EXPECT_EQ(a, b);
  }
  TuneAggregate b;
  EXPECT_FALSE(StringToTuneAggregate("median", &b));
}

}  // namespace
}  // namespace t3tune
