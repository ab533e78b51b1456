// Private to the evaluator: branch-free log, exp and direct powers for doubles, written so that the compiler
// vectorises them (no int64 arithmetic shifts, no int64 <-> double conversions, one 16-entry table). Every
// backend (portable, AVX2, AVX-512) runs these same operations in the same order, so they give the same bits
// on every CPU: each multiply-add that is meant to be fused is an explicit Fma (a single rounding: the FMA
// instruction where the CPU has it, the C library's correctly rounded fma() on plain x86-64), and the
// evaluator's sources are compiled with -ffp-contract=off so that the compiler fuses nothing else (in no
// build type). The fused ones are where GCC fused them when these kernels were tuned on AVX-512, so the
// numbers computed then did not move.
//
// Accuracy (tests/fls_unit_power_test.cpp checks against std::log / std::exp):
// - log: fdlibm's e_log.c reduction (x = 2^k * m, m in [sqrt(1/2), sqrt(2)), s = (m - 1) / (m + 1)) and its
//   degree-14 polynomial in s, error < 1 ulp; subnormal inputs are scaled by 2^54 first; x > 0 required.
// - exp: x = k ln2 + r with a Cody-Waite split of ln2, |r| <= ln2 / 2, Taylor series to r^13 (truncation
//   < 1e-17 relative, evaluated by Estrin's scheme), 2^k applied in two halves so results down into the
//   subnormals are right; the argument is clamped to [-746, 709.8], so below about -745 the result is 0.
// - the direct power PowSeries (d^p for d in (0, 1], UnitPowSeries): see there.
#pragma once

#include <cstdint>
#include <cstring>

#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {
namespace poly_math {

inline double FromBits(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

inline std::uint64_t ToBits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

// c ? a : b through bit masks: with the default -ftrapping-math GCC will not if-convert a floating-point
// select that feeds arithmetic, and a branch stops vectorisation.
inline std::uint64_t MaskOf(bool c) { return -static_cast<std::uint64_t>(c); }
inline double Select(bool c, double a, double b) {
  const std::uint64_t m = MaskOf(c);
  return FromBits((ToBits(a) & m) | (ToBits(b) & ~m));
}

constexpr double kShift = 0x1.8p52;  // adding it rounds to an integer held in the low mantissa bits

// 2^k for an integer-valued k in [-1022, 1023].
inline double TwoTo(double k) { return FromBits((ToBits(k + kShift) - ToBits(kShift) + 1023) << 52); }

// a * b + c rounded once. Where the compiler targets FMA this is the instruction; on plain x86-64 a call to
// the C library's fma() (correctly rounded: the same bits, slower).
__attribute__((always_inline)) inline double Fma(double a, double b, double c) { return __builtin_fma(a, b, c); }

// The multiply-adds of ExpTaylor for doubles (ExpTaylor is also run on AVX-512 vectors, avx512_math.hpp).
struct ScalarFma {
  __attribute__((always_inline)) static double Apply(double a, double b, double c) { return Fma(a, b, c); }
};

// *out = exp(r) for |r| <= ln2 / 2: Taylor series to r^13 by Estrin's scheme (a batch of 8 is latency-bound,
// and Estrin's tree is 4 FMAs deep where Horner's rule is 13). For double and for vectors of doubles (through
// references: a vector passed by value would change the ABI where AVX is off); F::Apply(a, b, c) = a * b + c
// rounded once, b and c vectors or doubles.
template <typename F, typename V>
__attribute__((always_inline)) inline void ExpTaylor(const V& r, V* out) {
  const V r2 = r * r;
  const V r4 = r2 * r2;
  const V r8 = r4 * r4;
  const V a0 = r + 1.0;
  const V a1 = F::Apply(r, 1.0 / 6, 1.0 / 2);
  const V a2 = F::Apply(r, 1.0 / 120, 1.0 / 24);
  const V a3 = F::Apply(r, 1.0 / 5040, 1.0 / 720);
  const V a4 = F::Apply(r, 1.0 / 362880, 1.0 / 40320);
  const V a5 = F::Apply(r, 1.0 / 39916800, 1.0 / 3628800);
  const V a6 = F::Apply(r, 1.0 / 6227020800, 1.0 / 479001600);
  const V b0 = F::Apply(a1, r2, a0);
  const V b1 = F::Apply(a3, r2, a2);
  const V b2 = F::Apply(a5, r2, a4);
  const V c0 = F::Apply(b1, r4, b0);
  const V c1 = F::Apply(a6, r4, b2);
  *out = F::Apply(c1, r8, c0);
}

__attribute__((always_inline)) inline double Exp(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0x1.62e42fefa3800p-1;
  constexpr double kLn2Lo = 0x1.ef35793c76730p-45;
  x = Select(x < -746.0, -746.0, x);
  x = Select(x > 709.8, 709.8, x);
  const double k = Fma(x, kLog2e, kShift) - kShift;  // nearest integer to x / ln2
  const double r = Fma(-k, kLn2Lo, Fma(-k, kLn2Hi, x));
  double p;
  ExpTaylor<ScalarFma>(r, &p);
  // 2^k = 2^h * 2^(k - h), h = round(k / 2): both halves are normal numbers for k in [-1076, 1024], so
  // subnormal results come out right.
  const double h = (0.5 * k + kShift) - kShift;
  return TwoTo(k - h) * (TwoTo(h) * p);
}

__attribute__((always_inline)) inline double Log(double x) {
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kLg1 = 6.666666666666735130e-01, kLg2 = 3.999999999940941908e-01;
  constexpr double kLg3 = 2.857142874366239149e-01, kLg4 = 2.222219843214978396e-01;
  constexpr double kLg5 = 1.818357216161805012e-01, kLg6 = 1.531383769920937332e-01;
  constexpr double kLg7 = 1.479819860511658591e-01;
  const bool subnormal = x < 0x1p-1022;
  x = x * Select(subnormal, 0x1p54, 1.0);
  // Offset the bits so that the exponent field puts m in [sqrt(1/2), sqrt(2)) (as musl's log does).
  std::uint64_t u = ToBits(x) + (0x3ff0000000000000ULL - 0x3fe6a09e00000000ULL);
  // The exponent as a double, by the same shift trick (an int64 -> double conversion does not vectorise).
  const double dk = FromBits((u >> 52) + (ToBits(kShift) - 0x3ff) - (MaskOf(subnormal) & 54)) - kShift;
  u = (u & 0x000fffffffffffffULL) + 0x3fe6a09e00000000ULL;
  const double f = FromBits(u) - 1.0;
  const double half_f = 0.5 * f;  // hfsq = half_f * f, fused into both of its uses
  const double s = f / (f + 2.0);
  const double z = s * s;
  const double w = z * z;
  const double t1_over_w = Fma(Fma(w, kLg6, kLg4), w, kLg2);  // t1 = w * t1_over_w
  const double t2 = Fma(Fma(Fma(w, kLg7, kLg5), w, kLg3), w, kLg1) * z;
  const double sum = Fma(t1_over_w, w, Fma(half_f, f, t2));  // hfsq + t2 + t1
  const double low = Fma(-half_f, f, Fma(sum, s, dk * kLn2Lo));  // s * sum + dk ln2_lo - hfsq
  return Fma(dk, kLn2Hi, low + f);
}

// c_i of UnitPowSeries, for the table lookups of PowSeries here and in avx512_math.hpp.
alignas(64) inline constexpr double kSeriesReciprocal[UnitPowSeries::kTable] = {
    UnitPowSeries::Reciprocal(0),  UnitPowSeries::Reciprocal(1),  UnitPowSeries::Reciprocal(2),
    UnitPowSeries::Reciprocal(3),  UnitPowSeries::Reciprocal(4),  UnitPowSeries::Reciprocal(5),
    UnitPowSeries::Reciprocal(6),  UnitPowSeries::Reciprocal(7),  UnitPowSeries::Reciprocal(8),
    UnitPowSeries::Reciprocal(9),  UnitPowSeries::Reciprocal(10), UnitPowSeries::Reciprocal(11),
    UnitPowSeries::Reciprocal(12), UnitPowSeries::Reciprocal(13), UnitPowSeries::Reciprocal(14),
    UnitPowSeries::Reciprocal(15)};

// d^s.p for d in (0, 1] by the series route of UnitPowSeries, in scalar operations: the same operations, in
// the same order, as the AVX-512 kernel (avx512_math.hpp's PowSeries does them with getexp, getmant,
// vpermt2pd, roundscale and vscalefpd), so the same bits:
//   e = floor(log2 d), m = d / 2^e in [1, 2) (subnormals scaled by 2^54 first);
//   i = the top four bits of m's mantissa; t = m c_i - 1 (one FMA), |t| < 1/32;
//   d^p = 2^k * 2^f * c_i^(-p) * (1 + t)^p with p e = k + f, k an integer, |f| <= 1/2: p e is split exactly
//   (a product and its FMA residual), 2^f = exp(f ln2) by ExpTaylor, (1 + t)^p by the binomial series;
//   2^k applied with one rounding (as vscalefpd): directly while the result is normal, else through 2^-100.
// d == 1 gives exactly 1 (membership exactly 0 at a support end). Accuracy: within 8 ulp of pow() over (0, 1]
// for 0 < p <= 2 (tests/membership_test.cpp holds it to 2e-15).
__attribute__((always_inline)) inline double PowSeries(double d, const UnitPowSeries& s) {
  static_assert(UnitPowSeries::kTable == 16 && UnitPowSeries::kDegree == 10, "the code below is written for these");
  const bool subnormal = d < 0x1p-1022;
  const std::uint64_t u = ToBits(d * Select(subnormal, 0x1p54, 1.0));
  const double e = FromBits((u >> 52) + (ToBits(kShift) - 0x3ff) - (MaskOf(subnormal) & 54)) - kShift;
  const std::uint64_t mantissa = u & 0x000fffffffffffffULL;
  const double m = FromBits(mantissa | 0x3ff0000000000000ULL);
  const int i = static_cast<int>(mantissa >> 48);
  const double t = Fma(m, kSeriesReciprocal[i], -1.0);
  const double* a = s.coef;
  const double t2 = t * t;
  const double t4 = t2 * t2;
  const double t8 = t4 * t4;
  const double q0 = Fma(t, a[1], 1.0), q1 = Fma(t, a[3], a[2]), q2 = Fma(t, a[5], a[4]), q3 = Fma(t, a[7], a[6]);
  const double q4 = Fma(t, a[9], a[8]);
  const double r0 = Fma(t2, q1, q0), r1 = Fma(t2, q3, q2), r2 = Fma(t2, a[10], q4);
  const double series = Fma(t8, r2, Fma(t4, r1, r0));
  const double hi = s.p * e;
  const double lo = Fma(s.p, e, -hi);
  const double k = (hi + kShift) - kShift;  // round to nearest, ties to even (as roundscale)
  const double f = (hi - k) + lo;
  const double f_ln2 = f * 0.6931471805599453;
  double two_f;
  ExpTaylor<ScalarFma>(f_ln2, &two_f);
  const double all_but_2k = (series * s.scale[i]) * two_f;
  // k <= 0 here (d <= 1); all_but_2k is in [1/2, 2], so the product is normal and exact for k >= -1021. Below,
  // a first exact step to 2^(k + 100) (k clamped at -1100: every result there rounds to 0 anyway), then one
  // rounding into the subnormals.
  const double k_low = Select(k < -1100.0, -1100.0, k);
  const double normal = all_but_2k * TwoTo(Select(k < -1021.0, 0.0, k));
  const double tiny = (all_but_2k * TwoTo(Select(k < -1021.0, k_low + 100.0, 0.0))) * 0x1p-100;
  return Select(d == 1.0, 1.0, Select(k < -1021.0, tiny, normal));
}

// The batch policy of UnitPowers for these kernels (the portable and AVX2 backends; AVX-512 adds to it).
// Batches are padded to whole kUnitPowerChunk chunks, so the loops are straight vector code: a scalar tail of
// 2-7 values cost more than the whole vector part.
struct PolyBatchMath {
  static constexpr bool kDirectPow = true;
  // The evaluator's multiply-adds (rule sums, type reduction): rounded once on every backend.
  static double MulAdd(double a, double b, double c) { return Fma(a, b, c); }
  static void Log(const double* in, int count, double* out) {
    for (int i = 0; i < count; i += kUnitPowerChunk) {
      for (int k = 0; k < kUnitPowerChunk; ++k) out[i + k] = poly_math::Log(in[i + k]);
    }
  }
  static void Exp(const double* in, int count, double* out) {
    for (int i = 0; i < count; i += kUnitPowerChunk) {
      for (int k = 0; k < kUnitPowerChunk; ++k) out[i + k] = poly_math::Exp(in[i + k]);
    }
  }
  // out[m] = d[m]^s.p for m < count (a multiple of kUnitPowerChunk); in == out allowed.
  static void Pow(const double* d, int count, const UnitPowSeries& s, double* out) {
    for (int i = 0; i < count; i += kUnitPowerChunk) {
      double chunk[kUnitPowerChunk];
      for (int k = 0; k < kUnitPowerChunk; ++k) chunk[k] = PowSeries(d[i + k], s);
      for (int k = 0; k < kUnitPowerChunk; ++k) out[i + k] = chunk[k];
    }
  }
};

}  // namespace poly_math
}  // namespace t3tune
