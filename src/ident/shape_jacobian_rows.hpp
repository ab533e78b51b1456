// Private to src/ident: one sample's row of d y / d shape, by the method the costs were asked for
// (ShapeDerivatives): FlsShapeGradient's chain rule, or ceres::Jet through the evaluator (built on first use).
// Both equation-error costs hold one per scratch; this is the single place that picks the method.
#pragma once

#include <memory>
#include <vector>

#include "fls_jet_parameters.hpp"
#include "t3tune/ident/fls_shape_gradient.hpp"

namespace t3tune::internal {

class ShapeJacobianRows {
 public:
  // First-order consequents always take the Jet path (the chain rule of FlsShapeGradient is for constants).
  ShapeJacobianRows(const FlsParameterVector& pv, ShapeDerivatives method)
      : pv_(pv), method_(pv.layout().FirstOrder() ? ShapeDerivatives::kJet : method), analytic_(pv) {}

  // Raw shape and consequent blocks (borrowed until the next call).
  void SetParameters(const double* shape, const double* consequents) {
    if (method_ == ShapeDerivatives::kJet) {
      if (!jet_) jet_ = std::make_unique<ShapeGradient>(pv_);
      jet_->SetValues(shape, consequents);
    } else {
      analytic_.SetParameters(shape, consequents);
    }
  }
  // row[id] = d y(x) / d shape[id] for the returned ids (the MFs whose upper support holds x); other entries
  // untouched. p: the same parameters mapped to the evaluator's arrays (the Jet path finds the active MFs).
  const std::vector<int>& Compute(const FlsParameters<double>& p, const double* x, double* row) {
    if (method_ == ShapeDerivatives::kJet) {
      FindActiveMfs(pv_.layout(), p, x, &active_);
      ShapeIds(pv_, active_.mfs, &ids_);
      jet_->Compute(x, ids_, row);
    } else {
      analytic_.Compute(x, row, &ids_);
    }
    return ids_;
  }

 private:
  const FlsParameterVector& pv_;
  ShapeDerivatives method_;
  std::unique_ptr<ShapeGradient> jet_;
  FlsShapeGradient analytic_;
  ActiveMfs active_;
  std::vector<int> ids_;
};

}  // namespace t3tune::internal
