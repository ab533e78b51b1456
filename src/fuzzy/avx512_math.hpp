// Private to the evaluator: the AVX-512 batch policy. Log and Exp are poly_math's; Pow computes d^p for the
// plan's exp ops directly (UnitPowSeries), without the log -> exp chain that set the latency of a T3
// evaluation. Every function here is compiled for x86-64-v4 only, so it may be inlined only into code compiled
// for it (fls_evaluator.cpp's AVX-512 version, batch_math.cpp's).
//
// PowSeries, for d > 0 (zeros never reach it: the plan's row 0 holds 1 there):
//   e = floor(log2 d), m = d / 2^e in [1, 2) (getexp / getmant, exact, subnormals included);
//   i = the top four bits of m's mantissa; t = m c_i - 1 (one FMA), |t| < 1/32;
//   d^p = 2^k * 2^f * c_i^(-p) * (1 + t)^p with p e = k + f, k an integer, |f| <= 1/2: p e is split exactly
//   (a product and its FMA residual), 2^f = exp(f ln2) by poly_math's Taylor series, (1 + t)^p by the binomial
//   series, c_i^(-p) from a 16-entry table in two registers (vpermt2pd), 2^k by vscalefpd (no overflow or
//   lost subnormals). d == 1 gives exactly 1 (membership exactly 0 at a support end).
// Accuracy: within 8 ulp of pow() over (0, 1] for 0 < p <= 2 (tests/membership_test.cpp holds it to 2e-15).
#pragma once

#include <immintrin.h>

#include "poly_math.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {
namespace poly_math {

#define T3TUNE_AVX512 __attribute__((target("arch=x86-64-v4"), always_inline)) inline

typedef double V8 __attribute__((vector_size(64)));

T3TUNE_AVX512 __m512d PowSeries(__m512d d, const UnitPowSeries& s) {
  alignas(64) static constexpr double kRecip[16] = {
      UnitPowSeries::Reciprocal(0),  UnitPowSeries::Reciprocal(1),  UnitPowSeries::Reciprocal(2),
      UnitPowSeries::Reciprocal(3),  UnitPowSeries::Reciprocal(4),  UnitPowSeries::Reciprocal(5),
      UnitPowSeries::Reciprocal(6),  UnitPowSeries::Reciprocal(7),  UnitPowSeries::Reciprocal(8),
      UnitPowSeries::Reciprocal(9),  UnitPowSeries::Reciprocal(10), UnitPowSeries::Reciprocal(11),
      UnitPowSeries::Reciprocal(12), UnitPowSeries::Reciprocal(13), UnitPowSeries::Reciprocal(14),
      UnitPowSeries::Reciprocal(15)};
  // The masked forms with every lane on: the unmasked ones start from _mm512_undefined_pd(), which GCC 12
  // reports as maybe-uninitialised.
  constexpr __mmask8 kAll = 0xff;
  static_assert(UnitPowSeries::kTable == 16 && UnitPowSeries::kDegree == 10, "the code below is written for these");
  const __m512d e = _mm512_mask_getexp_pd(d, kAll, d);
  const __m512d m = _mm512_mask_getmant_pd(d, kAll, d, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_src);
  // vpermt2pd reads the low 4 bits of each index: the mantissa's top 4 bits after this shift.
  const __m512i bits = _mm512_castpd_si512(m);
  const __m512i i = _mm512_mask_srli_epi64(bits, kAll, bits, 48);
  const __m512d c = _mm512_permutex2var_pd(_mm512_load_pd(kRecip), i, _mm512_load_pd(kRecip + 8));
  const __m512d scale = _mm512_permutex2var_pd(_mm512_loadu_pd(s.scale), i, _mm512_loadu_pd(s.scale + 8));
  const V8 t = (V8)_mm512_fmsub_pd(m, c, _mm512_set1_pd(1.0));
  // (1 + t)^p to t^10 by Estrin's scheme.
  const double* a = s.coef;
  const V8 t2 = t * t;
  const V8 t4 = t2 * t2;
  const V8 t8 = t4 * t4;
  const V8 q0 = 1.0 + t * a[1], q1 = a[2] + t * a[3], q2 = a[4] + t * a[5], q3 = a[6] + t * a[7];
  const V8 q4 = a[8] + t * a[9];
  const V8 r0 = q0 + t2 * q1, r1 = q2 + t2 * q3, r2 = q4 + t2 * a[10];
  const V8 series = (r0 + t4 * r1) + t8 * r2;
  // p e = hi + lo exactly; k = round(hi); f = (hi - k) + lo, |f| <= 1/2.
  const __m512d p = _mm512_set1_pd(s.p);
  const __m512d hi = _mm512_mul_pd(p, e);
  const __m512d lo = _mm512_fmsub_pd(p, e, hi);
  const __m512d k = _mm512_mask_roundscale_pd(hi, kAll, hi, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  const V8 f = (V8)_mm512_add_pd(_mm512_sub_pd(hi, k), lo);
  const V8 f_ln2 = f * 0.6931471805599453;
  V8 two_f;
  ExpTaylor(f_ln2, &two_f);
  const V8 all_but_2k = (series * (V8)scale) * two_f;
  const __m512d r = _mm512_mask_scalef_pd(k, kAll, (__m512d)all_but_2k, k);
  return _mm512_mask_mov_pd(r, _mm512_cmp_pd_mask(d, _mm512_set1_pd(1.0), _CMP_EQ_OQ), _mm512_set1_pd(1.0));
}

// PolyBatchMath plus the direct power (UnitPowers' kDirectPow policy).
struct Avx512BatchMath : PolyBatchMath {
  static constexpr bool kDirectPow = true;
  // out[m] = d[m]^s.p for m < count (a multiple of kUnitPowerChunk); in == out allowed.
  // Not always_inline: RunUnitPowerPlan is not compiled for AVX-512 on its own; the evaluator's `flatten`
  // inlines it there.
  __attribute__((target("arch=x86-64-v4"))) static void Pow(const double* d, int count, const UnitPowSeries& s,
                                                             double* out) {
    for (int m = 0; m < count; m += kUnitPowerChunk) _mm512_storeu_pd(out + m, PowSeries(_mm512_loadu_pd(d + m), s));
  }
};

#undef T3TUNE_AVX512

}  // namespace poly_math
}  // namespace t3tune
