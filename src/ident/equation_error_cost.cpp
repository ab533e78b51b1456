#include "t3tune/ident/equation_error_cost.hpp"

#include <algorithm>
#include <memory>

#include "fls_jet_parameters.hpp"
#include "shape_jacobian_rows.hpp"

namespace t3tune {

struct EquationErrorCost::Scratch {
  Scratch(const FlsParameterVector& pv, ShapeDerivatives method)
      : arrays(pv), ws(pv.layout()), regressor(pv.layout()), shape_rows(pv, method) {}
  FlsArrays<double> arrays;
  FlsWorkspace<double> ws;
  FlsRegressor<double> regressor;
  internal::ShapeJacobianRows shape_rows;
};

EquationErrorCost::EquationErrorCost(const FlsParameterVector* pv, const double* x, const double* y, int count,
                                     const ceres::LossFunction* loss, ShapeDerivatives shape_derivatives)
    : pv_(pv), x_(x), y_(y), count_(count), loss_(loss),
      scratch_(std::make_unique<Scratch>(*pv, shape_derivatives)) {
  set_num_residuals(count);
  mutable_parameter_block_sizes()->push_back(pv->ShapeSize());
  mutable_parameter_block_sizes()->push_back(pv->ConsequentSize());
}

EquationErrorCost::~EquationErrorCost() = default;

bool EquationErrorCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  Scratch& s = *scratch_;
  const FlsLayout& layout = pv_->layout();
  const int n = layout.NumInputs();
  const int ns = pv_->ShapeSize(), nc = pv_->ConsequentSize(), m = pv_->ConsequentsPerSide();
  pv_->Map(parameters[0], parameters[1], &s.arrays);
  const FlsParameters<double> p = s.arrays.View();
  double* jac_shape = jacobians != nullptr ? jacobians[0] : nullptr;
  double* jac_cons = jacobians != nullptr ? jacobians[1] : nullptr;
  if (jac_shape != nullptr) {
    std::fill(jac_shape, jac_shape + static_cast<size_t>(count_) * ns, 0.0);
    s.shape_rows.SetParameters(parameters[0], parameters[1]);
  }
  for (int i = 0; i < count_; ++i) {
    const double* xi = x_ + static_cast<size_t>(i) * n;
    double r = EvaluateFls(layout, p, xi, &s.ws, jac_cons != nullptr ? &s.regressor : nullptr) - y_[i];
    const double factor = internal::ApplyRobustLoss(loss_, &r);
    residuals[i] = r;
    if (jac_cons != nullptr) {
      double* row = jac_cons + static_cast<size_t>(i) * nc;
      if (pv_->Tied()) {
        for (int l = 0; l < m; ++l) row[l] = factor * (s.regressor.upper[l] + s.regressor.lower[l]);
      } else {
        for (int l = 0; l < m; ++l) {
          row[l] = factor * s.regressor.upper[l];
          row[m + l] = factor * s.regressor.lower[l];
        }
      }
    }
    if (jac_shape == nullptr) continue;
    double* row = jac_shape + static_cast<size_t>(i) * ns;
    const std::vector<int>& ids = s.shape_rows.Compute(p, xi, row);
    if (factor != 1.0) {
      for (int id : ids) row[id] *= factor;
    }
  }
  return true;
}

}  // namespace t3tune
