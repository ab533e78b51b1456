// The consequents of an FLS for fixed MFs by linear least squares: y is linear in them
// (y = xi_u . wbar + xi_l . wlow, the evaluator's regressor), so
//
//   min_w  sum_i (xi_i . w - y_i)^2 + |A (w - w0)|^2
//
// is one symmetric positive definite solve (A: the consequent rows of the regularisation, which make it
// definite even for rules no sample fires). Only each sample's nonzero regressor entries are accumulated.
//
//   FitConsequents(pv, shape.data(), x.data(), y.data(), n, ConsequentPrior(pv, reg, n), cons.data());
#pragma once

#include "t3tune/ident/fls_parameter_vector.hpp"
#include "t3tune/ident/linear_prior.hpp"

namespace t3tune {

// x: `count` rows of NumInputs() values. Writes ConsequentSize() values to `consequents`.
// Returns false (consequents untouched) when the system is not positive definite.
bool FitConsequents(const FlsParameterVector& pv, const double* shape, const double* x, const double* y, int count,
                    const LinearPrior& prior, double* consequents);

}  // namespace t3tune
