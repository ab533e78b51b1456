// Equation error with the consequents projected out (variable projection, Golub-Pereyra; Kaufman's
// Jacobian). y is linear in the consequents w, so for given MF shape parameters theta the best w is one
// regularised linear least-squares solve,
//
//   w*(theta) = argmin_w |Phi(theta) w - y|^2 + |A w|^2      (Phi: the evaluator's regressor rows),
//
// and Ceres only searches theta (3 * number of MFs parameters instead of 3 * MFs + 2 * rules). Residuals:
// [Phi w* - y ; A w*] (data rows, then the consequent-prior rows). Jacobian (Kaufman):
//
//   J = [J_theta - Phi G ; -A G],   G = (Phi^T Phi + A^T A)^-1 Phi^T J_theta,
//
// J_theta = d(Phi w)/d theta at fixed w = w*, by FlsShapeGradient's chain rule (default) or ceres::Jet
// through the parameterisation and EvaluateFls (ShapeDerivatives::kJet), only on the MFs each sample touches. The reduced problem is better conditioned than the joint one
// and needs far fewer Levenberg-Marquardt iterations.
//
//   VariableProjectionCost cost(&pv, x, y, n, &consequent_prior, threads);
//   problem.AddResidualBlock(&cost, nullptr, shape.data());   // with DO_NOT_TAKE_OWNERSHIP, or new
//   ...; cost.Consequents(shape.data(), cons.data());         // w*(theta) at the solution
//
// The sample loop runs in `num_threads` OpenMP threads over a fixed number of chunks that are summed in
// a fixed order, so results do not depend on the thread count. No robust loss (the inner problem would
// become iteratively reweighted); identification falls back to the joint problem for robust losses.
#pragma once

#include <memory>

#include <ceres/cost_function.h>

#include "t3tune/ident/fls_parameter_vector.hpp"
#include "t3tune/ident/fls_shape_gradient.hpp"
#include "t3tune/ident/linear_prior.hpp"

namespace t3tune {

class VariableProjectionCost : public ceres::CostFunction {
 public:
  // The data and the prior are borrowed. The prior must be on the consequent block with origin 0 or not.
  VariableProjectionCost(const FlsParameterVector* pv, const double* x, const double* y, int count,
                         const LinearPrior* consequent_prior, int num_threads,
                         ShapeDerivatives shape_derivatives = ShapeDerivatives::kAnalytic);
  ~VariableProjectionCost() override;
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  // w*(theta); false when the inner system is not positive definite.
  bool Consequents(const double* shape, double* consequents) const;

 private:
  struct Chunk;
  bool Solve(const double* shape) const;  // regressors, normal equations and w* for this shape

  const FlsParameterVector* pv_;
  const double* x_;
  const double* y_;
  int count_;
  const LinearPrior* prior_;
  int num_threads_;
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace t3tune
