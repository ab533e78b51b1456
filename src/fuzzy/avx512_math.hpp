// Private to the evaluator: the AVX-512 batch policy. Log and Exp are poly_math's; Pow is poly_math's
// PowSeries (see there for the method and accuracy) in AVX-512 instructions: getexp / getmant (exact,
// subnormals included), the 16-entry tables in two registers each (vpermt2pd), roundscale, and vscalefpd for
// 2^k (no overflow or lost subnormals). The same operations in the same order as the scalar PowSeries, so the
// same bits (tests/evaluator_backend_test.cpp compares them). Every function here is compiled for x86-64-v4
// only, so it may be inlined only into code compiled for it (fls_evaluator.cpp's AVX-512 version,
// batch_math.cpp's).
#pragma once

#include <immintrin.h>

#include "poly_math.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {
namespace poly_math {

#define T3TUNE_AVX512 __attribute__((target("arch=x86-64-v4"), always_inline)) inline

typedef double V8 __attribute__((vector_size(64)));

// a * b + c rounded once, lane by lane, on 8-lane vectors (b and c vectors or broadcast doubles). Written
// with __builtin_fma and no target of its own, so that ExpTaylor (which has none either) may call it; inlined
// into the AVX-512 code, each loop becomes one vfmadd.
struct LaneFma {
  __attribute__((always_inline)) static V8 Apply(const V8& a, const V8& b, const V8& c) {
    V8 r;
    for (int k = 0; k < 8; ++k) r[k] = __builtin_fma(a[k], b[k], c[k]);
    return r;
  }
  __attribute__((always_inline)) static V8 Apply(const V8& a, double b, double c) {
    V8 r;
    for (int k = 0; k < 8; ++k) r[k] = __builtin_fma(a[k], b, c);
    return r;
  }
  __attribute__((always_inline)) static V8 Apply(const V8& a, double b, const V8& c) {
    V8 r;
    for (int k = 0; k < 8; ++k) r[k] = __builtin_fma(a[k], b, c[k]);
    return r;
  }
};

T3TUNE_AVX512 __m512d PowSeries(__m512d d, const UnitPowSeries& s) {
  // The masked forms with every lane on: the unmasked ones start from _mm512_undefined_pd(), which GCC 12
  // reports as maybe-uninitialised.
  constexpr __mmask8 kAll = 0xff;
  const __m512d e = _mm512_mask_getexp_pd(d, kAll, d);
  const __m512d m = _mm512_mask_getmant_pd(d, kAll, d, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_src);
  // vpermt2pd reads the low 4 bits of each index: the mantissa's top 4 bits after this shift.
  const __m512i bits = _mm512_castpd_si512(m);
  const __m512i i = _mm512_mask_srli_epi64(bits, kAll, bits, 48);
  const __m512d c =
      _mm512_permutex2var_pd(_mm512_load_pd(kSeriesReciprocal), i, _mm512_load_pd(kSeriesReciprocal + 8));
  const __m512d scale = _mm512_permutex2var_pd(_mm512_loadu_pd(s.scale), i, _mm512_loadu_pd(s.scale + 8));
  const V8 t = (V8)_mm512_fmsub_pd(m, c, _mm512_set1_pd(1.0));
  // (1 + t)^p to t^10 by Estrin's scheme.
  const double* a = s.coef;
  const V8 t2 = t * t;
  const V8 t4 = t2 * t2;
  const V8 t8 = t4 * t4;
  const V8 q0 = LaneFma::Apply(t, a[1], 1.0), q1 = LaneFma::Apply(t, a[3], a[2]);
  const V8 q2 = LaneFma::Apply(t, a[5], a[4]), q3 = LaneFma::Apply(t, a[7], a[6]);
  const V8 q4 = LaneFma::Apply(t, a[9], a[8]);
  const V8 r0 = LaneFma::Apply(t2, q1, q0), r1 = LaneFma::Apply(t2, q3, q2);
  const V8 r2 = LaneFma::Apply(t2, a[10], q4);
  const V8 series = LaneFma::Apply(t8, r2, LaneFma::Apply(t4, r1, r0));
  // p e = hi + lo exactly; k = round(hi); f = (hi - k) + lo, |f| <= 1/2.
  const __m512d p = _mm512_set1_pd(s.p);
  const __m512d hi = _mm512_mul_pd(p, e);
  const __m512d lo = _mm512_fmsub_pd(p, e, hi);
  const __m512d k = _mm512_mask_roundscale_pd(hi, kAll, hi, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  const V8 f = (V8)_mm512_add_pd(_mm512_sub_pd(hi, k), lo);
  const V8 f_ln2 = f * 0.6931471805599453;
  V8 two_f;
  ExpTaylor<LaneFma>(f_ln2, &two_f);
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

// PolyBatchMath with the direct power in AVX-512 registers, and the register compaction of stage 1.
struct Avx512BatchMath : PolyBatchMath {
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
