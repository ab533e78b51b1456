// C code for evaluating one FLS (docs/definitions.md#the-fuzzy-system) with its numbers baked in: the estimator of the controller on
// its own, for a deployment that needs only the model (or for checking the generator against EvaluateFls).
//
//   CCode code = GenerateFlsC(ReadModelFile("model.json"), options);
//   // NAME.h declares
//   //   NAME_real NAME_fls(const NAME_real* x, const NAME_real* wbar, const NAME_real* wlow,
//   //                      NAME_real* xi_upper, NAME_real* xi_lower);      (regressor pointers may be NULL)
//   //   extern const NAME_real NAME_upper_rules[NAME_FLS_NUM_RULES], NAME_lower_rules[...];  the model's consequents
//   // so y = NAME_fls(x, NAME_upper_rules, NAME_lower_rules, NULL, NULL) is the model file's value at x.
//
// The evaluation mirrors t3tune::EvaluateFls operation by operation (src/deploy/fls_c_template.hpp), the clamp to
// [min c, max c], NaN in -> NaN out and a zero denominator -> 0 included. In double precision the two agree to a
// few ulp, not bit for bit: the library's kernels use vectorised log/exp and, on CPUs with FMA, fused
// multiply-adds; the C code uses libm and plain arithmetic (docs/deploy.md has the measured differences).
// Inputs are in the model's order; x is not modified.
#pragma once

#include "t3tune/deploy/c_code.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {

// Throws std::invalid_argument when the model is invalid or the options are (CCodeOptions::IsValid), or when a
// value does not fit the chosen precision.
CCode GenerateFlsC(const FlsModel& model, const CCodeOptions& options);

}  // namespace t3tune
