// Membership of one MF at one level `a` (SPEC section 2), written once for any scalar (double, ceres::Jet).
//
//   du = min(1, |x - c| / wu),  U_a = 1 - du^(1/a)
//   dl = min(1, |x - c| / wl),  L_a = 1 - dl^a
//
// At x == c the value is 1 and the derivative is taken as 0 (no NaN from |.| or pow at 0).
#pragma once

#include <cmath>

namespace t3tune {

// d^p for d in [0, 1], p > 0, with d == 0 -> 0 and zero derivative (avoids 0 * inf in autodiff).
template <typename T>
inline T UnitPower(const T& d, double p) {
  using std::pow;
  if (!(d > T(0.0))) return T(0.0);
  if (p == 1.0) return d;
  if (p == 2.0) return d * d;
  return pow(d, p);
}

// Normalised distance min(1, |x - c| / w); exactly 0 at the centre with zero derivative.
template <typename T>
inline T NormalisedDistance(const T& x, const T& c, const T& w) {
  T diff = x - c;
  if (diff == T(0.0)) return T(0.0);
  if (diff < T(0.0)) diff = -diff;
  T d = diff / w;
  return d < T(1.0) ? d : T(1.0);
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
