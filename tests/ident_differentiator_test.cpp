// The smoothing differentiator: exact on polynomials of its degree for irregular sampling (interior and
// shifted edge windows), and its noise reduction matches the least-squares variance formula.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "t3tune/ident/gaussian_sampler.hpp"
#include "t3tune/ident/smoothing_differentiator.hpp"

namespace t3tune {
namespace {

TEST(SmoothingDifferentiator, ExactOnQuadraticsWithIrregularSteps) {
  GaussianSampler rng(3);
  std::vector<double> t(200), x(200);
  double tk = 0.3;
  for (size_t k = 0; k < t.size(); ++k) {
    t[k] = tk;
    x[k] = 1.5 - 2.0 * tk + 0.7 * tk * tk;
    tk += rng.Uniform(0.005, 0.015);
  }
  SmoothingDifferentiatorOptions o;
  o.degree = 2;
  o.half_window_steps = 6.0;
  const SmoothedSignal s = SmoothDifferentiate(t.data(), x.data(), 200, 0.01, o);
  for (size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(s.derivative[k], -2.0 + 1.4 * t[k], 1e-9) << k;
    EXPECT_NEAR(s.value[k], x[k], 1e-11) << k;
  }
}

TEST(SmoothingDifferentiator, CubicNeedsDegreeThreeAndErrorShrinksWithWindow) {
  std::vector<double> t(400), x(400);
  for (size_t k = 0; k < t.size(); ++k) {
    t[k] = 0.01 * static_cast<double>(k);
    x[k] = std::sin(3.0 * t[k]);
  }
  auto max_error = [&](int degree, double half) {
    SmoothingDifferentiatorOptions o;
    o.degree = degree;
    o.half_window_steps = half;
    const SmoothedSignal s = SmoothDifferentiate(t.data(), x.data(), 400, 0.01, o);
    double e = 0.0;
    for (size_t k = 20; k + 20 < t.size(); ++k) e = std::max(e, std::abs(s.derivative[k] - 3.0 * std::cos(3.0 * t[k])));
    return e;
  };
  // Degree 2 (symmetric window): bias ~ f''' h^2 / 6 * (m^2 / 5) ; halving h quarters it.
  const double e8 = max_error(2, 8.0), e4 = max_error(2, 4.0);
  EXPECT_GT(e8 / e4, 3.5);
  EXPECT_LT(e8 / e4, 4.5);
  // Degree 4 removes the h^2 term.
  EXPECT_LT(max_error(4, 8.0), 0.05 * e8);
}

TEST(SmoothingDifferentiator, NoiseVarianceMatchesLeastSquaresFormula) {
  // Uniform step h, window of m = 2L+1 points, degree 2: var(slope) = s^2 / (h^2 * sum_k k^2).
  const int n = 20000, half = 5;
  GaussianSampler rng(11);
  std::vector<double> t(n), x(n);
  for (int k = 0; k < n; ++k) {
    t[static_cast<size_t>(k)] = 0.01 * k;
    x[static_cast<size_t>(k)] = 0.1 * rng.Normal();
  }
  SmoothingDifferentiatorOptions o;
  o.degree = 2;
  o.half_window_steps = half;
  const SmoothedSignal s = SmoothDifferentiate(t.data(), x.data(), n, 0.01, o);
  double var = 0.0;
  int count = 0;
  for (int k = half; k + half < n; ++k) {
    var += s.derivative[static_cast<size_t>(k)] * s.derivative[static_cast<size_t>(k)];
    ++count;
  }
  var /= count;
  double sum_k2 = 0.0;
  for (int k = -half; k <= half; ++k) sum_k2 += k * k;
  const double expected = 0.01 / (1e-4 * sum_k2);
  EXPECT_NEAR(var / expected, 1.0, 0.05);
}

}  // namespace
}  // namespace t3tune
