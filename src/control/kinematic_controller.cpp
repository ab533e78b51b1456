#include "t3tune/control/kinematic_controller.hpp"

#include <algorithm>
#include <cmath>

namespace t3tune {

ControllerOutput KinematicController::Step(const ControllerInput& in) {
  ControllerOutput o;
  for (int i = 0; i < 3; ++i) o.e[i] = in.z[i] - in.ref.zd[i];
  const double ud1 = in.ref.ud[0];
  const double raw[2] = {ud1 - gains_.k1 * o.e[0],
                         in.ref.ud[1] - gains_.k2 * ud1 * o.e[2] - gains_.k3 * std::fabs(ud1) * o.e[1]};
  for (int i = 0; i < 2; ++i) {
    o.u_ff[i] = in.ref.ud[i];
    o.u[i] = std::clamp(raw[i], -gains_.u_max, gains_.u_max);
    o.saturated = o.saturated || o.u[i] != raw[i];
  }
  return o;
}

}  // namespace t3tune
