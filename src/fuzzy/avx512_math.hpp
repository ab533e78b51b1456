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

// The distances |x - c_j| and widths w_j of one input's MFs j < count (lanes beyond: distance 0, width 1); returns
// the lanes whose support contains x, |x - c_j| < w_j. Shared by the evaluator's AVX-512 stage 1 and the dense
// T1 / T2 kernel (avx512_dense_two_input.hpp).
T3TUNE_AVX512 __mmask8 SupportDistances(double x, const double* c, const double* w, int count, __m512d* d,
                                        __m512d* width) {
  const __mmask8 lanes = static_cast<__mmask8>((1u << count) - 1);
  *width = _mm512_mask_loadu_pd(_mm512_set1_pd(1.0), lanes, w);
  *d = _mm512_abs_pd(_mm512_sub_pd(_mm512_set1_pd(x), _mm512_maskz_loadu_pd(lanes, c)));
  return _mm512_mask_cmp_pd_mask(lanes, *d, *width, _CMP_LT_OQ);
}

// 8 int32 lanes sign-extended to 8 int64 lanes. (The intrinsics' unmasked form starts from an undefined
// register that GCC 12 reports as maybe-uninitialised; the masked form with every lane on costs ~5 ns of T3.)
T3TUNE_AVX512 __m512i Widen(__m256i v) {
  typedef int V8si __attribute__((vector_size(32)));
  typedef long long V8di __attribute__((vector_size(64)));
  return (__m512i)__builtin_convertvector((V8si)v, V8di);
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
  // The evaluator's stage 1 for one footprint side of two inputs with at most 8 MFs each (EvaluateKernel uses
  // it when the policy has it): the MFs with |x_i - c| < w of both inputs, compacted in registers (input 0's
  // first, each in MF order) and stored as whole 8-lane rows, the width stage 2 loads them in (scalar stores
  // under a vector load do not forward; 12 % of a T3 evaluation). x: the clamped inputs; c, w: both inputs'
  // centres and widths; diff[s] = |x_i - c_j|, width[s] = w_j, index[s] = j; count[i] = input i's active MFs.
  // Lanes past the active ones hold finite filler (the first row: distance 0, width 1; the second: copies of
  // input 1's entries), never read as slots. diff, width and index need room for 16 values.
  __attribute__((target("arch=x86-64-v4"))) static void CompactTwoInputs(const double* x, const double* c,
                                                                          const double* w, const int* mfs,
                                                                          double* diff, double* width, int* index,
                                                                          int* count) {
    const __m512d one = _mm512_set1_pd(1.0);
    const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    __m512d d[2], wc[2];
    __m256i j[2];
    for (int i = 0; i < 2; ++i) {
      const int off = i == 0 ? 0 : mfs[0];
      __m512d dv, wv;
      const __mmask8 active = SupportDistances(x[i], c + off, w + off, mfs[i], &dv, &wv);
      d[i] = _mm512_maskz_compress_pd(active, dv);
      wc[i] = _mm512_mask_compress_pd(one, active, wv);
      j[i] = _mm256_maskz_compress_epi32(active, iota);
      count[i] = __builtin_popcount(active);
    }
    // Lane k of the first row: input 0's k-th active MF for k < count[0], else input 1's (k - count[0])-th.
    const __m256i from1 = _mm256_add_epi32(iota, _mm256_set1_epi32(8 - count[0]));
    const __mmask8 from0 = _mm256_cmplt_epi32_mask(iota, _mm256_set1_epi32(count[0]));
    const __m256i pick = _mm256_mask_blend_epi32(from0, from1, iota);
    const __m512i pick64 = Widen(pick);
    _mm512_storeu_pd(diff, _mm512_permutex2var_pd(d[0], pick64, d[1]));
    _mm512_storeu_pd(width, _mm512_permutex2var_pd(wc[0], pick64, wc[1]));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(index), _mm256_permutex2var_epi32(j[0], pick, j[1]));
    if (count[0] + count[1] > 8) {  // the rest of input 1's: its lanes 8 - count[0] onwards
      const __m512i rest = Widen(from1);
      _mm512_storeu_pd(diff + 8, _mm512_permutex2var_pd(d[1], rest, d[1]));
      _mm512_storeu_pd(width + 8, _mm512_permutex2var_pd(wc[1], rest, wc[1]));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(index + 8), _mm256_permutexvar_epi32(from1, j[1]));
    }
  }
};

#undef T3TUNE_AVX512

}  // namespace poly_math
}  // namespace t3tune
