// Summary statistics of one experiment cell and the paired comparison of two cells that share their seeds.
//
//   MeanInterval m = MeanWithInterval(values);          // mean, 95 % Student-t interval [lower, upper]
//   WilcoxonResult w = WilcoxonSignedRank(x, y);        // paired, two-sided, H0: x - y symmetric about 0
//   if (w.p_value < 0.05) ...                           // w.w_plus, w.n (non-zero pairs), w.exact
//
// Wilcoxon signed-rank test (Wilcoxon 1945; zero differences dropped, Wilcoxon's convention): the |x_i - y_i|
// are ranked (ties get the average rank), W+ = sum of the ranks of the positive differences.
//  - exact: when there are no ties and n <= kWilcoxonExactMaxN, p = min(1, 2 min(P(W+ <= w), P(W+ >= w))) from
//    the exact null distribution (every sign pattern equally likely: 2^n patterns, counted by the subset-sum
//    recursion);
//  - otherwise the normal approximation with the tie correction and a continuity correction of 1/2:
//    E = n (n + 1) / 4, Var = n (n + 1)(2n + 1) / 24 - sum_ties (t^3 - t) / 48,
//    z = (|W+ - E| - 1/2) / sqrt(Var) (0 when negative), p = erfc(z / sqrt 2).
// n = 0 (all pairs equal) gives p = 1.
#pragma once

#include <vector>

namespace t3tune {

struct MeanInterval {
  double mean = 0.0;
  double std_dev = 0.0;      // sample standard deviation (n - 1); 0 for n < 2
  double half_width = 0.0;   // t_{0.975, n-1} std_dev / sqrt(n); 0 for n < 2
  double lower() const { return mean - half_width; }
  double upper() const { return mean + half_width; }
};

// Mean and its 95 % interval from the Student t distribution with n - 1 degrees of freedom.
MeanInterval MeanWithInterval(const std::vector<double>& values);

constexpr int kWilcoxonExactMaxN = 50;

struct WilcoxonResult {
  int n = 0;              // pairs with a non-zero difference
  double w_plus = 0.0;    // sum of the ranks of the positive differences x - y
  double z = 0.0;         // the normal approximation's statistic (0 when exact)
  double p_value = 1.0;   // two-sided
  bool exact = false;
};

// Throws std::invalid_argument when x and y differ in size or hold a non-finite value.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace t3tune
