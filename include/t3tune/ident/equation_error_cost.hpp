// Equation-error residuals of an FLS over a block of samples: r_i = FLS(x_i) - y_i, where y_i is the
// identification target (z3' from the smoothing differentiator minus z2*u1).
//
//   FlsParameterVector pv(structure);
//   auto* cost = new EquationErrorCost(&pv, x, y, count, loss);   // x: count rows of n inputs, row-major
//   problem.AddResidualBlock(cost, nullptr, shape.data(), consequents.data());
//
// Parameter blocks: the shape and consequent blocks of FlsParameterVector. Derivatives:
// - consequents: exact, the evaluator's regressor (y is linear in wbar and wlow);
// - shape: the hand-derived chain rule of FlsShapeGradient (ShapeDerivatives::kAnalytic, the default), or
//   ceres::Jet through the parameterisation and EvaluateFls, seeded only on the MFs the sample touches, in
//   one pass of the smallest Jet width (8 to 32) that holds them (kJet). Same numbers, kAnalytic ~5x faster.
// `loss` (may be null; not owned; must outlive the cost) is applied to each residual separately, so the
// block's cost is exactly 1/2 sum_i rho(r_i^2) (pass the loss here, not to AddResidualBlock).
// The data arrays are borrowed. One object must not be evaluated from two threads at once (it keeps
// workspaces); Ceres evaluates each residual block on one thread.
#pragma once

#include <memory>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include "t3tune/ident/fls_parameter_vector.hpp"
#include "t3tune/ident/fls_shape_gradient.hpp"

namespace t3tune {

class EquationErrorCost : public ceres::CostFunction {
 public:
  EquationErrorCost(const FlsParameterVector* pv, const double* x, const double* y, int count,
                    const ceres::LossFunction* loss,
                    ShapeDerivatives shape_derivatives = ShapeDerivatives::kAnalytic);
  ~EquationErrorCost() override;
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  struct Scratch;
  const FlsParameterVector* pv_;
  const double* x_;
  const double* y_;
  int count_;
  const ceres::LossFunction* loss_;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace t3tune
