// The classical kinematic tracking law of the chained form, a baseline beside the fuzzy controller: it uses
// the measured errors and the reference only and makes no estimate of F + d (fhat = 0).
//   u1 = ud1 - k1 e1,   u2 = ud2 - k2 ud1 e3 - k3 |ud1| e2,   each clipped to [-u_max, u_max]
// For a constant ud1 != 0 and Delta = 0 the error decays exponentially (e1 at rate k1; (e2, e3) a damped
// second-order system with stiffness k2 ud1^2 and damping k3 |ud1|); an unknown Delta leaves the offset
// e3 = k3 Delta / (k2 |ud1|), which is what the estimator of the fuzzy controller removes.
#pragma once

#include <memory>

#include "t3tune/control/controller_interface.hpp"

namespace t3tune {

struct KinematicGains {
  double k1 = 2.0, k2 = 4.0, k3 = 4.0;
  double u_max = 10.0;
};

class KinematicController final : public Controller {
 public:
  explicit KinematicController(const KinematicGains& gains = KinematicGains()) : gains_(gains) {}
  void Reset() override {}
  ControllerOutput Step(const ControllerInput& in) override;
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<KinematicController>(gains_); }

 private:
  KinematicGains gains_;
};

}  // namespace t3tune
