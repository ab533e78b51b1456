// The closed-loop right-hand side, written once for any scalar: the error dynamics of SPEC section 1 plus
// the reference's z3d, which is integrated alongside (x[3]) because it depends on F.
//
//   x = [e1, e2, e3, z3d],  u held over the control period,  w the process noise (held likewise)
//   e1'  = u1 - u1d
//   e2'  = u2 - u2d
//   e3'  = [F(z) - F(zd)] + d(t) + w + z2 (u1 - u1d) + e2 u1d      (= z3' - z3d', z2 = zd2 + e2)
//   z3d' = F(zd) + z2d u1d
// F(z) - F(zd) is computed from differences (ChainedPlant::FDifference), so e keeps full precision while
// z3d grows like 0.32 e^t.
#pragma once

#include "t3tune/dynamics/chained_plant.hpp"
#include "t3tune/dynamics/reference.hpp"

namespace t3tune {

constexpr int kErrorStateSize = 4;

template <typename T>
inline void ErrorDynamics(const ChainedPlant& plant, double t, const T* x, const double* u, double w, T* dx) {
  const double u1d = Reference::U1d(t), u2d = Reference::U2d(t);
  const T zd[3] = {T(Reference::Z1d(t)), T(Reference::Z2d(t)), x[3]};
  const T z2 = zd[1] + x[1];
  dx[0] = T(u[0] - u1d);
  dx[1] = T(u[1] - u2d);
  dx[2] = plant.FDifference(zd, x) + plant.D(t) + w + z2 * (u[0] - u1d) + x[1] * u1d;
  dx[3] = plant.F(zd) + zd[1] * u1d;
}

}  // namespace t3tune
