// A linear penalty on one parameter block as a Ceres cost: residuals r = A (p - p0) with a sparse,
// constant A. Identification uses it for its regularisation (fls_regularisation.hpp); the same rows enter
// the linear least-squares initial guess, so the initial guess and the Ceres fit minimise the same cost.
//
//   LinearPrior prior(block_size);
//   prior.AddRow({{3, 1.0}, {4, -2.0}, {5, 1.0}}, weight);   // weight * (p3 - 2 p4 + p5)
//   problem.AddResidualBlock(new LinearPriorCost(prior), nullptr, block);
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>

namespace t3tune {

struct LinearPrior {
  struct Row {
    std::vector<std::pair<int, double>> terms;  // (index in the block, coefficient), weight included
  };
  int block_size = 0;
  std::vector<double> origin;  // p0 (zeros unless set)
  std::vector<Row> rows;

  explicit LinearPrior(int size) : block_size(size), origin(static_cast<size_t>(size), 0.0) {}
  void AddRow(std::vector<std::pair<int, double>> terms, double weight);
  bool Empty() const { return rows.empty(); }
  // Adds A^T A to the dense symmetric `normal` (block_size^2, row-major) and A^T A p0 to `rhs`.
  void AccumulateNormal(double* normal, double* rhs) const;
  double Cost(const double* p) const;  // 1/2 |A (p - p0)|^2
};

class LinearPriorCost : public ceres::CostFunction {
 public:
  explicit LinearPriorCost(LinearPrior prior);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  LinearPrior prior_;
};

}  // namespace t3tune
