// The double evaluator: the one templated kernel of fls_evaluator.hpp, instantiated for double with
// poly_math.hpp's kernels and compiled three times, one function per backend
// (include/t3tune/fuzzy/evaluator_backend.hpp): plain x86-64 (fused multiply-adds through the C library's
// fma()), AVX2 + FMA, AVX-512 with the register versions of avx512_math.hpp, and there T1 / T2 on two inputs
// take the dense kernel of avx512_dense_two_input.hpp. All of them perform the same IEEE operations in the
// same order (this file is compiled with -ffp-contract=off: only the explicit fused multiply-adds are fused),
// so every backend gives the same bits. Each call goes through the active backend's
// entry of a table (one relaxed atomic load and an indirect call, as GCC's load-time multiversioning did).
// `flatten` inlines the whole kernel into each version, so every loop in it is compiled for the same vector
// width (mixing widths between a writer and the next reader made stores fail to forward and cost more than
// the work).
#include "t3tune/fuzzy/fls_evaluator.hpp"

#include "avx512_math.hpp"
#include "avx512_dense_two_input.hpp"
#include "evaluator_backend_internal.hpp"
#include "poly_math.hpp"

namespace t3tune {
namespace {

using Evaluator = double (*)(const FlsLayout&, const FlsParameters<double>&, const double*, FlsWorkspace<double>*,
                             FlsRegressor<double>*, bool general_only);
using Compactor = bool (*)(const double*, const double*, const double*, const int*, double*, double*, int*, int*);

__attribute__((flatten)) double EvaluatePortable(const FlsLayout& layout, const FlsParameters<double>& p,
                                                 const double* x, FlsWorkspace<double>* ws,
                                                 FlsRegressor<double>* regressor, bool) {
  return fls_internal::EvaluateFlsWith<double, poly_math::PolyBatchMath>(layout, p, x, ws, regressor);
}

bool NoCompaction(const double*, const double*, const double*, const int*, double*, double*, int*, int*) {
  return false;
}

#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__)

__attribute__((target("arch=x86-64-v3"), flatten)) double EvaluateAvx2(const FlsLayout& layout,
                                                                       const FlsParameters<double>& p,
                                                                       const double* x, FlsWorkspace<double>* ws,
                                                                       FlsRegressor<double>* regressor, bool) {
  return fls_internal::EvaluateFlsWith<double, poly_math::PolyBatchMath>(layout, p, x, ws, regressor);
}
__attribute__((target("arch=x86-64-v4"), flatten)) double EvaluateAvx512(const FlsLayout& layout,
                                                                         const FlsParameters<double>& p,
                                                                         const double* x, FlsWorkspace<double>* ws,
                                                                         FlsRegressor<double>* regressor,
                                                                         bool general_only) {
  // The dense kernel rounds the general kernel's operations (see its header);
  // DenseTwoInputKernelGivesTheGeneralKernelsBits guards that.
  if (!general_only && fls_internal::IsDenseTwoInput(layout)) {
    return fls_internal::EvaluateDenseTwoInput(layout, p, x, ws, regressor);
  }
  return fls_internal::EvaluateFlsWith<double, poly_math::Avx512BatchMath>(layout, p, x, ws, regressor);
}

__attribute__((target("arch=x86-64-v4"))) bool CompactAvx512(const double* x, const double* c, const double* w,
                                                             const int* mfs, double* diff, double* width,
                                                             int* index, int* count) {
  poly_math::Avx512BatchMath::CompactTwoInputs(x, c, w, mfs, diff, width, index, count);
  return true;
}

// Indexed by fuzzy_internal::BackendIndex.
constexpr Evaluator kEvaluators[fuzzy_internal::kNumBackends] = {EvaluatePortable, EvaluateAvx2, EvaluateAvx512};
constexpr Compactor kCompactors[fuzzy_internal::kNumBackends] = {NoCompaction, NoCompaction, CompactAvx512};

#else

// Only the portable variant is compiled; the selection refuses the others.
constexpr Evaluator kEvaluators[fuzzy_internal::kNumBackends] = {EvaluatePortable, EvaluatePortable,
                                                                 EvaluatePortable};
constexpr Compactor kCompactors[fuzzy_internal::kNumBackends] = {NoCompaction, NoCompaction, NoCompaction};

#endif

}  // namespace

double EvaluateFls(const FlsLayout& layout, const FlsParameters<double>& p, const double* x,
                   FlsWorkspace<double>* ws, FlsRegressor<double>* regressor) {
  // First-order consequents take one path compiled for plain x86-64 on every backend (fls_evaluator.hpp).
  if (layout.FirstOrder()) return fls_internal::EvaluateFirstOrder<double, StdBatchMath>(layout, p, x, ws, regressor);
  return kEvaluators[fuzzy_internal::ActiveBackend()](layout, p, x, ws, regressor, false);
}

bool fls_internal::UsesDenseTwoInputKernel(const FlsLayout& layout) {
  return fuzzy_internal::ActiveBackend() == fuzzy_internal::kAvx512Backend && IsDenseTwoInput(layout);
}

bool fls_internal::CompactTwoInputsForTest(const double* x, const double* c, const double* w, const int* mfs,
                                           double* diff, double* width, int* index, int* count) {
  return kCompactors[fuzzy_internal::ActiveBackend()](x, c, w, mfs, diff, width, index, count);
}

double fls_internal::EvaluateFlsGeneralKernel(const FlsLayout& layout, const FlsParameters<double>& p,
                                              const double* x, FlsWorkspace<double>* ws,
                                              FlsRegressor<double>* regressor) {
  if (layout.FirstOrder()) return fls_internal::EvaluateFirstOrder<double, StdBatchMath>(layout, p, x, ws, regressor);
  return kEvaluators[fuzzy_internal::ActiveBackend()](layout, p, x, ws, regressor, true);
}

FlsFlatParameters::FlsFlatParameters(const FlsModel& model) {
  for (const FlsInput& in : model.inputs) {
    centres.insert(centres.end(), in.centres.begin(), in.centres.end());
    upper_widths.insert(upper_widths.end(), in.upper_widths.begin(), in.upper_widths.end());
    lower_widths.insert(lower_widths.end(), in.lower_widths.begin(), in.lower_widths.end());
  }
  upper_rules = model.upper_rules;
  lower_rules = model.lower_rules;
}

FlsEvaluator::FlsEvaluator(const FlsModel& model) : layout_(model), params_(model), workspace_(layout_) {}

}  // namespace t3tune
