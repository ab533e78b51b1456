#include "t3tune/ident/baseline_models.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace t3tune {
namespace {

// Every multi-index of `n` entries with total degree <= degree, by increasing total degree.
void Exponents(int n, int degree, std::vector<std::vector<int>>* out) {
  for (int total = 0; total <= degree; ++total) {
    std::vector<int> e(static_cast<size_t>(n), 0);
    // Enumerate compositions of `total` into n parts (first input's exponent decreasing).
    std::vector<std::vector<int>> level;
    auto rec = [&](auto&& self, int i, int left) -> void {
      if (i == n - 1) {
        e[static_cast<size_t>(i)] = left;
        level.push_back(e);
        return;
      }
      for (int k = left; k >= 0; --k) {
        e[static_cast<size_t>(i)] = k;
        self(self, i + 1, left - k);
      }
    };
    if (n > 0) rec(rec, 0, total);
    out->insert(out->end(), level.begin(), level.end());
  }
}

void Monomials(const PolynomialBaseline& p, const double* x, double* row) {
  const size_t n = p.mean.size();
  std::vector<double> z(n);
  for (size_t i = 0; i < n; ++i) z[i] = (x[i] - p.mean[i]) / p.scale[i];
  for (size_t t = 0; t < p.exponents.size(); ++t) {
    double v = 1.0;
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < p.exponents[t][i]; ++k) v *= z[i];
    }
    row[t] = v;
  }
}

}  // namespace

double PolynomialBaseline::Evaluate(const double* x) const {
  std::vector<double> row(exponents.size());
  Monomials(*this, x, row.data());
  double y = 0.0;
  for (size_t t = 0; t < row.size(); ++t) y += coefficients[t] * row[t];
  return y;
}

double MeanBaseline(const IdentData& d) {
  double sum = 0.0;
  int count = 0;
  for (int k = 0; k < d.NumSamples(); ++k) {
    if (d.validation[static_cast<size_t>(k)]) continue;
    sum += d.y[static_cast<size_t>(k)];
    ++count;
  }
  if (count == 0) throw std::invalid_argument("MeanBaseline: no training samples");
  return sum / count;
}

PolynomialBaseline FitPolynomialBaseline(const IdentData& d, int degree, double ridge) {
  if (degree < 0 || !(ridge >= 0.0)) throw std::invalid_argument("FitPolynomialBaseline: need degree >= 0, ridge >= 0");
  const int n = d.NumInputs();
  PolynomialBaseline p;
  p.degree = degree;
  Exponents(n, degree, &p.exponents);
  p.mean.assign(static_cast<size_t>(n), 0.0);
  p.scale.assign(static_cast<size_t>(n), 0.0);
  int count = 0;
  for (int k = 0; k < d.NumSamples(); ++k) {
    if (d.validation[static_cast<size_t>(k)]) continue;
    ++count;
    for (int i = 0; i < n; ++i) p.mean[static_cast<size_t>(i)] += d.x[static_cast<size_t>(k * n + i)];
  }
  if (count == 0) throw std::invalid_argument("FitPolynomialBaseline: no training samples");
  for (double& m : p.mean) m /= count;
  for (int k = 0; k < d.NumSamples(); ++k) {
    if (d.validation[static_cast<size_t>(k)]) continue;
    for (int i = 0; i < n; ++i) {
      const double e = d.x[static_cast<size_t>(k * n + i)] - p.mean[static_cast<size_t>(i)];
      p.scale[static_cast<size_t>(i)] += e * e;
    }
  }
  for (double& s : p.scale) s = s > 0.0 ? std::sqrt(s / count) : 1.0;
  const int terms = p.NumTerms();
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(terms, terms);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(terms);
  Eigen::VectorXd row(terms);
  for (int k = 0; k < d.NumSamples(); ++k) {
    if (d.validation[static_cast<size_t>(k)]) continue;
    Monomials(p, &d.x[static_cast<size_t>(k * n)], row.data());
    normal.selfadjointView<Eigen::Lower>().rankUpdate(row);
    rhs += row * d.y[static_cast<size_t>(k)];
  }
  normal = normal.selfadjointView<Eigen::Lower>();
  for (int t = 1; t < terms; ++t) normal(t, t) += ridge * count;
  const Eigen::VectorXd c = normal.ldlt().solve(rhs);
  p.coefficients.assign(c.data(), c.data() + terms);
  return p;
}

}  // namespace t3tune
