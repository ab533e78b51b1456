#include "t3tune/ident/linear_prior.hpp"

#include <algorithm>

namespace t3tune {

void LinearPrior::AddRow(std::vector<std::pair<int, double>> terms, double weight) {
  for (auto& t : terms) t.second *= weight;
  rows.push_back({std::move(terms)});
}

void LinearPrior::AccumulateNormal(double* normal, double* rhs) const {
  const size_t n = static_cast<size_t>(block_size);
  for (const Row& row : rows) {
    double a_p0 = 0.0;
    for (const auto& [j, c] : row.terms) a_p0 += c * origin[static_cast<size_t>(j)];
    for (const auto& [j, cj] : row.terms) {
      rhs[j] += cj * a_p0;
      for (const auto& [k, ck] : row.terms) normal[static_cast<size_t>(j) * n + static_cast<size_t>(k)] += cj * ck;
    }
  }
}

double LinearPrior::Cost(const double* p) const {
  double c = 0.0;
  for (const Row& row : rows) {
    double r = 0.0;
    for (const auto& [j, a] : row.terms) r += a * (p[j] - origin[static_cast<size_t>(j)]);
    c += 0.5 * r * r;
  }
  return c;
}

LinearPriorCost::LinearPriorCost(LinearPrior prior) : prior_(std::move(prior)) {
  set_num_residuals(static_cast<int>(prior_.rows.size()));
  mutable_parameter_block_sizes()->push_back(prior_.block_size);
}

bool LinearPriorCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double* p = parameters[0];
  const size_t n = static_cast<size_t>(prior_.block_size);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    std::fill(jacobians[0], jacobians[0] + prior_.rows.size() * n, 0.0);
  }
  for (size_t r = 0; r < prior_.rows.size(); ++r) {
    double v = 0.0;
    for (const auto& [j, a] : prior_.rows[r].terms) {
      v += a * (p[j] - prior_.origin[static_cast<size_t>(j)]);
      if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][r * n + static_cast<size_t>(j)] += a;
    }
    residuals[r] = v;
  }
  return true;
}

}  // namespace t3tune
