// The reference trajectory of SPEC section 1 (paper (3)/(62)):
//   z1d' = u1d, z2d' = u2d, z3d' = F(zd) + z2d * u1d, u1d = exp(-5 t), u2d = exp(-2 t), zd(0) = 0.
// z1d, z2d and the inputs have closed forms; z3d depends on F and is integrated alongside the error state
// (it is its own state component, so its precision does not mix with the error's). For the case-study F,
// CaseStudyZ3d gives the closed form used by tests.
#pragma once

#include <cmath>

#include "t3tune/dynamics/chained_plant.hpp"
#include "t3tune/dynamics/reference_sample.hpp"

namespace t3tune {

struct Reference {
  static double U1d(double t) { return std::exp(-5.0 * t); }
  static double U2d(double t) { return std::exp(-2.0 * t); }
  static double Z1d(double t) { return -0.2 * std::expm1(-5.0 * t); }  // (1 - e^{-5t}) / 5
  static double Z2d(double t) { return -0.5 * std::expm1(-2.0 * t); }  // (1 - e^{-2t}) / 2

  // z3d' for the given F at time t and z3d.
  template <typename T>
  static T Z3dDot(const ChainedPlant& plant, double t, const T& z3d) {
    const T zd[3] = {T(Z1d(t)), T(Z2d(t)), z3d};
    return plant.F(zd) + zd[1] * U1d(t);
  }

  // The full sample the controller receives, given the integrated z3d.
  static ReferenceSample Sample(const ChainedPlant& plant, double t, double z3d);

  // Closed form of z3d for F = case study: z3d = sum_j c_j (e^t - e^{-l_j t}) / (1 + l_j).
  static double CaseStudyZ3d(double t);
};

}  // namespace t3tune
