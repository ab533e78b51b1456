// Membership of one MF at one level `a` (docs/definitions.md#the-fuzzy-system), written once for any scalar (double, ceres::Jet).
//
//   du = min(1, |x - c| / wu),  U_a = 1 - du^(1/a)
//   dl = min(1, |x - c| / wl),  L_a = 1 - dl^a
//
// x is NOT clamped here (the evaluator clamps inputs to the centre range first). At x == c the value is 1
// and the derivative is taken as 0 (no NaN from |.| or pow at 0). A NaN x gives NaN.
// These scalar functions are for plots and tests; EvaluateFls computes the same numbers with a prebuilt
// UnitPowerPlan for every level at once.
#pragma once

#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {

// Normalised distance min(1, |x - c| / w); exactly 0 at the centre with zero derivative; NaN stays NaN.
template <typename T>
inline T NormalisedDistance(const T& x, const T& c, const T& w) {
  T diff = x - c;
  if (diff == T(0.0)) return T(0.0);
  if (diff < T(0.0)) diff = -diff;
  T d = diff / w;
  return d > T(1.0) ? T(1.0) : d;
}

template <typename T>
inline T UpperMembership(const T& x, const T& c, const T& wu, double a) {
  return T(1.0) - UnitPower(NormalisedDistance(x, c, wu), 1.0 / a);
}

template <typename T>
inline T LowerMembership(const T& x, const T& c, const T& wl, double a) {
  return T(1.0) - UnitPower(NormalisedDistance(x, c, wl), a);
}

}  // namespace t3tune
