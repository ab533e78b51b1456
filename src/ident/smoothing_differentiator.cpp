#include "t3tune/ident/smoothing_differentiator.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Dense>

#include "t3tune/core/atomic_file.hpp"

namespace t3tune {

bool SmoothingDifferentiatorOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (degree < 1 || degree > 4) {
    return fail("SmoothingDifferentiatorOptions::degree = " + std::to_string(degree) + "; must be in 1..4");
  }
  if (!(half_window_steps > 0.0)) {
    return fail("SmoothingDifferentiatorOptions::half_window_steps = " + FormatDouble(half_window_steps) +
                "; must be > 0");
  }
  return true;
}

SmoothedSignal SmoothDifferentiate(const double* t, const double* x, int n, double median_step,
                                   const SmoothingDifferentiatorOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const int p = options.degree;
  if (n < p + 1) {
    throw std::invalid_argument("SmoothDifferentiate: " + std::to_string(n) + " samples; need at least " +
                                std::to_string(p + 1));
  }
  if (!(median_step > 0.0)) throw std::invalid_argument("SmoothDifferentiate: median_step must be > 0");
  const double h = options.half_window_steps * median_step;
  SmoothedSignal out;
  out.value.resize(static_cast<size_t>(n));
  out.derivative.resize(static_cast<size_t>(n));
  out.leverage.resize(static_cast<size_t>(n));
  Eigen::MatrixXd normal(p + 1, p + 1);
  Eigen::VectorXd rhs(p + 1), powers(p + 1);
  int lo = 0, hi = 0;  // window [lo, hi)
  for (int k = 0; k < n; ++k) {
    // Window [a, a + 2h] containing t_k, shifted inside the segment at its ends.
    double a = t[k] - h;
    a = std::min(a, t[n - 1] - 2.0 * h);
    a = std::max(a, t[0]);
    const double b = a + 2.0 * h;
    while (lo < n && t[lo] < a - 1e-12 * h) ++lo;
    if (hi < lo) hi = lo;
    while (hi < n && t[hi] <= b + 1e-12 * h) ++hi;
    int first = lo, last = hi;  // grow to the nearest samples until the fit is determined
    while (last - first < p + 2 && (first > 0 || last < n)) {
      const double left = first > 0 ? t[k] - t[first - 1] : 1e300;
      const double right = last < n ? t[last] - t[k] : 1e300;
      if (left <= right) --first; else ++last;
    }
    normal.setZero();
    rhs.setZero();
    for (int j = first; j < last; ++j) {
      const double s = (t[j] - t[k]) / h;  // scaled so the normal matrix stays well conditioned
      powers[0] = 1.0;
      for (int d = 1; d <= p; ++d) powers[d] = powers[d - 1] * s;
      normal.noalias() += powers * powers.transpose();
      rhs.noalias() += powers * x[j];
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt = normal.ldlt();
    const Eigen::VectorXd coef = ldlt.solve(rhs);
    // Sample k's own row is (1, 0, ..., 0): its weight in its smoothed value is (normal^-1)_00.
    out.leverage[static_cast<size_t>(k)] = ldlt.solve(Eigen::VectorXd::Unit(p + 1, 0))[0];
    out.value[static_cast<size_t>(k)] = coef[0];
    out.derivative[static_cast<size_t>(k)] = coef[1] / h;
  }
  return out;
}

}  // namespace t3tune
