// Private to the evaluator: branch-free log and exp for doubles, written so that the compiler vectorises
// them (no int64 arithmetic shifts, no int64 <-> double conversions, no tables). Included by the translation
// units that compile them for AVX2 + FMA and AVX-512 (batch_math.cpp, fls_evaluator.cpp).
//
// Why not the C library: a T3 evaluation needs about 30 logs and exps, and glibc's scalar calls (3-6 ns each
// here) were the largest single cost. Without vector units (the "default" build) the C library is faster
// than these polynomials and is used instead.
//
// Accuracy (tests/fls_unit_power_test.cpp checks against std::log / std::exp):
// - log: fdlibm's e_log.c reduction (x = 2^k * m, m in [sqrt(1/2), sqrt(2)), s = (m - 1) / (m + 1)) and its
//   degree-14 polynomial in s, error < 1 ulp; subnormal inputs are scaled by 2^54 first; x > 0 required.
// - exp: x = k ln2 + r with a Cody-Waite split of ln2, |r| <= ln2 / 2, Taylor series to r^13 (truncation
//   < 1e-17 relative, evaluated by Estrin's scheme), 2^k applied in two halves so results down into the subnormals are right; the argument
//   is clamped to [-746, 709.8], so below about -745 the result is 0.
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

// *out = exp(r) for |r| <= ln2 / 2: Taylor series to r^13 by Estrin's scheme (a batch of 8 is latency-bound,
// and Estrin's tree is 4 FMAs deep where Horner's rule is 13). For double and for GCC vectors of doubles
// (through references: a vector passed by value would change the ABI where AVX is off).
template <typename V>
__attribute__((always_inline)) inline void ExpTaylor(const V& r, V* out) {
  const V r2 = r * r;
  const V r4 = r2 * r2;
  const V r8 = r4 * r4;
  const V a0 = 1.0 + r;
  const V a1 = 1.0 / 2 + r * (1.0 / 6);
  const V a2 = 1.0 / 24 + r * (1.0 / 120);
  const V a3 = 1.0 / 720 + r * (1.0 / 5040);
  const V a4 = 1.0 / 40320 + r * (1.0 / 362880);
  const V a5 = 1.0 / 3628800 + r * (1.0 / 39916800);
  const V a6 = 1.0 / 479001600 + r * (1.0 / 6227020800);
  const V b0 = a0 + r2 * a1;
  const V b1 = a2 + r2 * a3;
  const V b2 = a4 + r2 * a5;
  const V c0 = b0 + r4 * b1;
  const V c1 = b2 + r4 * a6;
  *out = c0 + r8 * c1;
}

__attribute__((always_inline)) inline double Exp(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0x1.62e42fefa3800p-1;
  constexpr double kLn2Lo = 0x1.ef35793c76730p-45;
  x = Select(x < -746.0, -746.0, x);
  x = Select(x > 709.8, 709.8, x);
  const double k = (x * kLog2e + kShift) - kShift;  // nearest integer to x / ln2
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double p;
  ExpTaylor(r, &p);
  // 2^k = 2^h * 2^(k - h), h = round(k / 2): both halves are normal numbers for k in [-1076, 1024], so
  // subnormal results come out right.
  const double h = (0.5 * k + kShift) - kShift;
  return p * TwoTo(h) * TwoTo(k - h);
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
  const double hfsq = 0.5 * f * f;
  const double s = f / (2.0 + f);
  const double z = s * s;
  const double w = z * z;
  const double t1 = w * (kLg2 + w * (kLg4 + w * kLg6));
  const double t2 = z * (kLg1 + w * (kLg3 + w * (kLg5 + w * kLg7)));
  return s * (hfsq + t2 + t1) + dk * kLn2Lo - hfsq + f + dk * kLn2Hi;
}

// The batch policy of UnitPowers for these kernels. Batches are padded to whole kUnitPowerChunk chunks, so the
// loops are straight vector code: a scalar tail of 2-7 values cost more than the whole vector part.
struct PolyBatchMath {
  static constexpr bool kDirectPow = false;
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
};

}  // namespace poly_math
}  // namespace t3tune
