// The statistics of the Table 2 experiment against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "workflows/paired_statistics.hpp"

namespace t3tune {
namespace {

TEST(Table2Statistics, MeanIntervalFromStudentT) {
  // {1..5}: mean 3, s = sqrt(2.5), t_{0.975,4} = 2.776445 (tables), half width = 2.776445 * sqrt(2.5 / 5).
  const MeanInterval m = MeanWithInterval({1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.std_dev, std::sqrt(2.5), 1e-14);
  EXPECT_NEAR(m.half_width, 2.776445105 * std::sqrt(0.5), 1e-8);
  // n = 20: t_{0.975,19} = 2.093024 (tables).
  std::vector<double> v;
  for (int i = 0; i < 20; ++i) v.push_back(i % 2 == 0 ? 1.0 : -1.0);  // mean 0, s = sqrt(20/19)
  EXPECT_NEAR(MeanWithInterval(v).half_width, 2.093024054 * std::sqrt(20.0 / 19.0) / std::sqrt(20.0), 1e-8);
  EXPECT_EQ(MeanWithInterval({4.0}).half_width, 0.0);
}

TEST(Table2Statistics, WilcoxonExactSmallSamples) {
  // n = 5, all positive: W+ = 15, P(W+ >= 15) = 1/32 (one sign pattern of 32), two-sided 2/32.
  WilcoxonResult w = WilcoxonSignedRank({2, 3, 4, 5, 6}, {1, 1, 1, 1, 1});
  EXPECT_TRUE(w.exact);
  EXPECT_EQ(w.n, 5);
  EXPECT_DOUBLE_EQ(w.w_plus, 15.0);
  EXPECT_DOUBLE_EQ(w.p_value, 2.0 / 32.0);
  // d = (1, 2, -3, 4, 5, 6): W+ = 21 - 3 = 18; P(W+ >= 18) = P(W- <= 3) = #{{}, {1}, {2}, {3}, {1,2}} / 64.
  w = WilcoxonSignedRank({1, 2, -3, 4, 5, 6}, {0, 0, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(w.w_plus, 18.0);
  EXPECT_DOUBLE_EQ(w.p_value, 10.0 / 64.0);
  // n = 10, negatives at ranks 2, 5, 8: W+ = 40, W- = 15; 119 of the 1024 subsets of {1..10} sum to <= 15
  // (enumerated by brute force), p = 2 * 119 / 1024.
  w = WilcoxonSignedRank({0.5, -1.25, 2, 3.5, -4, 6, 7.5, -8, 9, 10.5}, std::vector<double>(10, 0.0));
  EXPECT_DOUBLE_EQ(w.w_plus, 40.0);
  EXPECT_DOUBLE_EQ(w.p_value, 238.0 / 1024.0);
  // Zero differences are dropped (Wilcoxon's convention): the first case plus two equal pairs.
  w = WilcoxonSignedRank({2, 3, 4, 5, 6, 7, 8}, {1, 1, 1, 1, 1, 7, 8});
  EXPECT_EQ(w.n, 5);
  EXPECT_DOUBLE_EQ(w.p_value, 2.0 / 32.0);
  // Swapping x and y mirrors W+ and keeps p.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({1, 1, 1, 1, 1}, {2, 3, 4, 5, 6}).w_plus, 0.0);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({1, 1, 1, 1, 1}, {2, 3, 4, 5, 6}).p_value, 2.0 / 32.0);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({1, 2}, {1, 2}).p_value, 1.0);
}

TEST(Table2Statistics, WilcoxonNormalApproximationWithTies) {
  // d = (1, 1, 2, 2, 2, -3, 4, 4, 5, 6, -7, 8), n = 12: average ranks 1.5 (x2), 4 (x3), 6, 7.5 (x2), 9, 10, 11, 12;
  // W+ = 3 + 12 + 15 + 9 + 10 + 12 = 61. E = 12 * 13 / 4 = 39; ties of sizes 2, 3, 2:
  // Var = 12 * 13 * 25 / 24 - (6 + 24 + 6) / 48 = 162.5 - 0.75 = 161.75; z = (22 - 0.5) / sqrt(161.75)
  // = 1.6905044; p = erfc(z / sqrt 2) = 0.0909315.
  const std::vector<double> d = {1, 1, 2, 2, 2, -3, 4, 4, 5, 6, -7, 8};
  const WilcoxonResult w = WilcoxonSignedRank(d, std::vector<double>(d.size(), 0.0));
  EXPECT_FALSE(w.exact);
  EXPECT_DOUBLE_EQ(w.w_plus, 61.0);
  EXPECT_NEAR(w.z, 1.6905044380, 1e-9);
  EXPECT_NEAR(w.p_value, 0.0909314899, 1e-9);
  // Without ties, n = 12, W+ = 61: 189 of the 4096 subsets of {1..12} sum to <= 17 (brute force), exact
  // p = 378 / 4096 = 0.0923, close to the approximation.
  std::vector<double> x;
  for (int i = 1; i <= 12; ++i) x.push_back(i == 6 || i == 11 ? -i : i);  // W+ = 78 - 17 = 61
  const WilcoxonResult e = WilcoxonSignedRank(x, std::vector<double>(12, 0.0));
  EXPECT_TRUE(e.exact);
  EXPECT_DOUBLE_EQ(e.p_value, 378.0 / 4096.0);
  EXPECT_NEAR(e.p_value, w.p_value, 0.01);
}

TEST(Table2Statistics, WilcoxonRejectsBadInput) {
  EXPECT_THROW(WilcoxonSignedRank({1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(WilcoxonSignedRank({1, NAN}, {1, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace t3tune
