// Private to the evaluator: T1 / T2 (every membership a triangle, exponent 1) on two inputs of at most 8 MFs
// each, dense in AVX-512 registers. The general kernel compacts the active MFs and walks the spanned rules
// with loops whose trip counts change from point to point; here each input's MFs are one register, inactive
// ones have membership 0, and the whole grid is walked with fixed trip counts (the model's MF counts): no
// slot arrays, no data-dependent branches. Adding the inactive MFs' exact zeros in the general kernel's
// order (0 * w = 0 and s + 0 = s: memberships are finite and non-negative, and rules outside the spanned
// ones count as 0) gives the same bits as the general kernel (tests/fls_evaluator_test.cpp compares the two
// on every case).
// Every function here is compiled for x86-64-v4 only (see avx512_math.hpp).
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <limits>

#include "avx512_math.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"

namespace t3tune {
namespace fls_internal {

#define T3TUNE_AVX512 __attribute__((target("arch=x86-64-v4"), always_inline)) inline

constexpr int kDenseTwoInputLanes = 8;  // MFs per input: one __m512d

// Whether EvaluateDenseTwoInput covers the layout.
inline bool IsDenseTwoInput(const FlsLayout& layout) {
  return layout.NumInputs() == 2 && std::max(layout.mfs[0], layout.mfs[1]) <= kDenseTwoInputLanes &&
         layout.upper_powers.IsIdentity() && layout.lower_powers.IsIdentity();
}

// One side of the footprint at one clamped input: m[j] = 1 - |x - c_j| / w_j where |x - c_j| < w_j, else 0
// (lanes j >= count: 0). Returns the active lanes.
T3TUNE_AVX512 __mmask8 TriangleMemberships(double x, const double* c, const double* w, int count, __m512d* m) {
  __m512d d, width;
  const __mmask8 active = poly_math::SupportDistances(x, c, w, count, &d, &width);
  *m = _mm512_maskz_sub_pd(active, _mm512_set1_pd(1.0), _mm512_div_pd(d, width));
  return active;
}

// Lanes 0 .. count - 1 of v added left to right from 0 (the general kernel's order).
T3TUNE_AVX512 double SumInOrder(__m512d v, int count) {
  alignas(64) double a[kDenseTwoInputLanes];
  _mm512_store_pd(a, v);
  double s = 0.0;
  for (int j = 0; j < count; ++j) s += a[j];
  return s;
}


// sum_j0 m0[j0] * (sum_j1 m1[j1] * rules[j0 * n1 + j1]) over the spanned rules (active0 x active1), each sum
// left to right as the general kernel's rule walk does: the inner sums for all j0 at once (lane j0, rules
// gathered by column), the outer one in order. Only spanned rules are read (a non-finite consequent elsewhere,
// e.g. mid-adaptation, must not reach y, as in the general kernel); the others count as 0.
// Fused multiply-adds where the general kernel has them (PolyBatchMath::MulAdd).
T3TUNE_AVX512 double DenseNumerator(__m512d m0, __m512d m1, const double* rules, int n0, int n1, __mmask8 active0,
                                    __mmask8 active1) {
  const __mmask8 lanes0 = static_cast<__mmask8>((1u << n0) - 1);
  const __m256i row_start = _mm256_mullo_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_epi32(n1));
  alignas(64) double m1a[kDenseTwoInputLanes];
  _mm512_store_pd(m1a, m1);
  __m512d t = _mm512_setzero_pd();
  for (int j1 = 0; j1 < n1; ++j1) {
    // Gathered for every row (independent of x, so off the critical path), then masked to the spanned ones.
    const __m512d column = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), lanes0,
                                                    _mm256_add_epi32(row_start, _mm256_set1_epi32(j1)), rules, 8);
    const __mmask8 spanned = (active1 >> j1) & 1 ? active0 : 0;
    t = _mm512_fmadd_pd(_mm512_set1_pd(m1a[j1]), _mm512_maskz_mov_pd(spanned, column), t);
  }
  alignas(64) double m0a[kDenseTwoInputLanes], ta[kDenseTwoInputLanes];
  _mm512_store_pd(m0a, m0);
  _mm512_store_pd(ta, t);
  double acc = 0.0;
  for (int j0 = 0; j0 < n0; ++j0) {
    acc = __builtin_fma(m0a[j0], ta[j0], acc);
    // Keeps this loop scalar (an in-order chain, like the general kernel's).
    __asm__("" : "+v"(acc));
  }
  return acc;
}

// out[j0 * n1 + j1] = (gain * m0[j0]) * m1[j1] for the whole grid.
T3TUNE_AVX512 void DenseRegressor(double gain, __m512d m0, __m512d m1, int n0, int n1, __mmask8 lanes1,
                                     double* out) {
  alignas(64) double m0a[kDenseTwoInputLanes];
  _mm512_store_pd(m0a, m0);
  for (int j0 = 0; j0 < n0; ++j0) {
    _mm512_mask_storeu_pd(out + j0 * n1, lanes1, _mm512_mul_pd(_mm512_set1_pd(gain * m0a[j0]), m1));
  }
}

// The general kernel's result (EvaluateKernel) for a layout with IsDenseTwoInput, same bits, same counters.
// Not inlined into the evaluator's AVX-512 version: inlined, it made the general kernel there ~6 % slower.
__attribute__((target("arch=x86-64-v4"), noinline)) inline double EvaluateDenseTwoInput(
    const FlsLayout& layout, const FlsParameters<double>& p, const double* x, FlsWorkspace<double>* ws,
    FlsRegressor<double>* regressor) {
  ++ws->evaluations;
  const int n0 = layout.mfs[0], n1 = layout.mfs[1];
  const bool tied = layout.type == FlsType::kT1;
  if (!(x[0] == x[0]) || !(x[1] == x[1])) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    FillRegressor(regressor, nan);
    return nan;
  }
  const __mmask8 lanes1 = static_cast<__mmask8>((1u << n1) - 1);
  const double* c1 = p.centres + n0;
  const double x0 = ClampToCentres(x[0], p.centres, n0), x1 = ClampToCentres(x[1], c1, n1);
  __m512d up0, up1, lo0 = _mm512_setzero_pd(), lo1 = _mm512_setzero_pd();
  const __mmask8 active_up0 = TriangleMemberships(x0, p.centres, p.upper_widths, n0, &up0);
  const __mmask8 active_up1 = TriangleMemberships(x1, c1, p.upper_widths + n0, n1, &up1);
  if (active_up0 == 0 || active_up1 == 0) {
    ++ws->zero_denominators;
    FillRegressor(regressor, 0.0);
    return 0.0;
  }
  bool use_lower = false;
  __mmask8 active_lo0 = 0, active_lo1 = 0;
  if (!tied) {
    active_lo0 = TriangleMemberships(x0, p.centres, p.lower_widths, n0, &lo0);
    active_lo1 = TriangleMemberships(x1, c1, p.lower_widths + n0, n1, &lo1);
    use_lower = active_lo0 != 0 && active_lo1 != 0;  // else every lower firing is 0
  }
  const double up_sum0 = SumInOrder(up0, n0), up_sum1 = SumInOrder(up1, n1);
  double den = up_sum0 * up_sum1;
  double num = DenseNumerator(up0, up1, p.upper_rules, n0, n1, active_up0, active_up1);
  if (use_lower) {
    const double l0 = SumInOrder(lo0, n0), l1 = SumInOrder(lo1, n1);
    den += l0 * l1;  // the general kernel's D_upper + D_lower: two roundings
    num += DenseNumerator(lo0, lo1, p.lower_rules, n0, n1, active_lo0, active_lo1);
  }
  // A zero denominator happens only by underflow here (every active MF has U > 0): y = 0.
  const bool zero = den == 0.0;
  double gain = zero ? 0.0 : layout.level_weight[0] / den;
  const double y = gain * num;
  if (zero) ++ws->zero_denominators;
  if (regressor != nullptr) {
    if (tied) gain *= 0.5;  // the tied lower half: dy/dw split evenly
    DenseRegressor(gain, up0, up1, n0, n1, lanes1, regressor->upper.data());
    if (tied) {
      std::copy(regressor->upper.begin(), regressor->upper.end(), regressor->lower.begin());
    } else if (use_lower) {
      DenseRegressor(gain, lo0, lo1, n0, n1, lanes1, regressor->lower.data());
    } else {
      std::fill(regressor->lower.begin(), regressor->lower.end(), 0.0);
    }
  }
  return y;
}

#undef T3TUNE_AVX512

}  // namespace fls_internal
}  // namespace t3tune
