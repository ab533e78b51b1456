// Output-error (multiple shooting) residuals of an FLS over one short window of a log: starting from the
// window's own initial state z3(t_0) (a parameter), integrate
//
//   z3' = FLS(x(t)) + z2(t) * u1(t)
//
// with RK4 from sample to sample (`substeps` steps per interval), the measured z2, u1 and the other model
// inputs interpolated linearly between samples, the model input named z3 (if any) taken from the
// integrated state and an input named t from the time. Residuals: (z3_pred(t_k) - z3_meas(t_k)) * scale
// for every sample k of the window (k = 0 anchors the state parameter); scale = 1 / window duration puts
// them in the units of y, so losses and regularisation weights mean the same as for equation error.
//
//   OutputErrorWindow w{...};
//   auto* cost = new OutputErrorCost(&pv, w, loss);
//   problem.AddResidualBlock(cost, nullptr, shape.data(), consequents.data(), &z3_start);
//
// Derivatives: ceres::Jet through RK4, the parameterisation and EvaluateFls, seeded on the parameters the
// window touches (its MFs, their rules, its state), kJetStride at a time. `loss` as in EquationErrorCost.
#pragma once

#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include "t3tune/ident/fls_parameter_vector.hpp"

namespace t3tune {

struct OutputErrorWindow {
  int count = 0;                         // samples in the window (>= 2)
  const double* t = nullptr;             // sample times
  const double* z3 = nullptr;            // measured z3 (the residual's target)
  const double* z2 = nullptr;
  const double* u1 = nullptr;
  std::vector<const double*> inputs;     // one per model input: its samples; nullptr = the state z3, or time
  std::vector<bool> input_is_time;       // per model input: true for "t"
  double scale = 1.0;
  int substeps = 1;
};

class OutputErrorCost : public ceres::CostFunction {
 public:
  OutputErrorCost(const FlsParameterVector* pv, OutputErrorWindow window, const ceres::LossFunction* loss);
  ~OutputErrorCost() override;
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  // The predicted z3 at each sample of the window for given parameters (no scaling, no loss).
  void Predict(const double* shape, const double* consequents, double z3_start, double* z3_out) const;

 private:
  struct Scratch;
  const FlsParameterVector* pv_;
  OutputErrorWindow w_;
  const ceres::LossFunction* loss_;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace t3tune
