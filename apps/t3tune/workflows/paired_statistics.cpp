#include "workflows/paired_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/students_t.hpp>

namespace t3tune {

MeanInterval MeanWithInterval(const std::vector<double>& v) {
  MeanInterval m;
  if (v.empty()) return m;
  const double n = static_cast<double>(v.size());
  m.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  if (v.size() < 2) return m;
  double q = 0.0;
  for (double x : v) q += (x - m.mean) * (x - m.mean);
  m.std_dev = std::sqrt(q / (n - 1.0));
  const boost::math::students_t t(n - 1.0);
  m.half_width = boost::math::quantile(t, 0.975) * m.std_dev / std::sqrt(n);
  return m;
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("WilcoxonSignedRank: x and y differ in size");
  std::vector<double> d;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) throw std::invalid_argument("WilcoxonSignedRank: non-finite value");
    if (x[i] != y[i]) d.push_back(x[i] - y[i]);
  }
  WilcoxonResult r;
  r.n = static_cast<int>(d.size());
  if (r.n == 0) return r;
  std::vector<size_t> order(d.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  // Average ranks over runs of equal |d|; the tie term sum (t^3 - t).
  double tie_term = 0.0;
  bool ties = false;
  for (size_t i = 0; i < order.size();) {
    size_t j = i + 1;
    while (j < order.size() && std::fabs(d[order[j]]) == std::fabs(d[order[i]])) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (size_t k = i; k < j; ++k) {
      if (d[order[k]] > 0.0) r.w_plus += rank;
    }
    const double t = static_cast<double>(j - i);
    if (j - i > 1) ties = true;
    tie_term += t * t * t - t;
    i = j;
  }
  const int n = r.n;
  if (!ties && n <= kWilcoxonExactMaxN) {
    // count[s] = number of subsets of {1..n} with sum s (each is one sign pattern with W+ = s).
    const int max_sum = n * (n + 1) / 2;
    std::vector<double> count(static_cast<size_t>(max_sum) + 1, 0.0);
    count[0] = 1.0;
    for (int k = 1; k <= n; ++k) {
      for (int s = max_sum; s >= k; --s) count[static_cast<size_t>(s)] += count[static_cast<size_t>(s - k)];
    }
    const int w = static_cast<int>(std::lround(r.w_plus));
    double below = 0.0, above = 0.0;
    for (int s = 0; s <= max_sum; ++s) {
      if (s <= w) below += count[static_cast<size_t>(s)];
      if (s >= w) above += count[static_cast<size_t>(s)];
    }
    const double total = std::ldexp(1.0, n);
    r.p_value = std::min(1.0, 2.0 * std::min(below, above) / total);
    r.exact = true;
    return r;
  }
  const double nn = static_cast<double>(n);
  const double mean = nn * (nn + 1.0) / 4.0;
  const double var = nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0 - tie_term / 48.0;
  if (!(var > 0.0)) return r;
  r.z = std::max(0.0, std::fabs(r.w_plus - mean) - 0.5) / std::sqrt(var);
  r.p_value = std::min(1.0, std::erfc(r.z / std::sqrt(2.0)));
  return r;
}

}  // namespace t3tune
