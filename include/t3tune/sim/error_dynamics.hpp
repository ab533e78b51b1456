// The closed-loop right-hand side in error coordinates, for any plant and reference:
//
//   x = [e1, e2, e3, s (the reference's integrated states), a (the applied inputs, with an actuator lag)]
//   u  = a when the scenario has an actuator lag (a' = (u_cmd - a) / tau), else the commanded u_cmd (held)
//   e1' = u1 - ud1,   e2' = u2 - ud2
//   e3' = Delta + d(t, z) + w + z2 (u1 - ud1) + e2 ud1            (= z3' - zd3', z2 = zd2 + e2)
//   Delta = F(z, u) - F(zd, ud)   for a reference that follows the plant (zd3' = F(zd) + zd2 ud1, the case
//           study); for a plant with an exact difference (the built-ins) computed from differences
//           (UnknownDynamics::FDifference) so e keeps full precision while zd3 grows like 0.32 e^t;
//   Delta = F(z)           for a kinematic path (zd3' = zd2 ud1).
// Delta + d is what the controller's estimator estimates (the `F_true` column).
#pragma once

#include "t3tune/dynamics/plant.hpp"
#include "t3tune/dynamics/reference.hpp"

namespace t3tune {

constexpr int kMaxLoopStateSize = 3 + kMaxReferenceStates + 2;
constexpr int kCaseStudyLoopSize = 4;  // the case study without actuator lag: e and zd3

class ErrorDynamics {
 public:
  // `tau`: the actuator time constants [s] (0 = none), or nullptr.
  ErrorDynamics(const UnknownDynamics& plant, const ReferenceTrajectory& reference, const double* tau = nullptr)
      : plant_(&plant), reference_(&reference), num_reference_states_(reference.NumStates()) {
    lag_ = tau != nullptr && (tau[0] > 0.0 || tau[1] > 0.0);
    for (int i = 0; i < 2; ++i) inverse_tau_[i] = lag_ && tau[i] > 0.0 ? 1.0 / tau[i] : 0.0;
  }

  int Size() const { return 3 + num_reference_states_ + (lag_ ? 2 : 0); }
  int ReferenceOffset() const { return 3; }
  // x(0) from e(0): the reference's initial states, actuators at rest.
  void InitialState(const double* e0, double* x) const {
    for (int i = 0; i < kMaxLoopStateSize; ++i) x[i] = 0.0;
    for (int i = 0; i < 3; ++i) x[i] = e0[i];
    reference_->InitialStates(x + 3);
  }
  // The inputs acting on the plant at x: the lagged state where a channel has a time constant, else u_cmd.
  void Applied(const double* x, const double* u_cmd, double* u) const {
    const double* a = x + 3 + num_reference_states_;
    for (int i = 0; i < 2; ++i) u[i] = inverse_tau_[i] > 0.0 ? a[i] : u_cmd[i];
  }

  // Delta (see above) at zd, e; f_zd = F(zd, t) under ud (only read when the reference follows the plant).
  double Delta(double t, const double* zd, const double* e, const double* u, double f_zd) const {
    if (reference_->FollowsPlant() && plant_->HasExactDifference()) return plant_->FDifference(zd, e, t, u);
    const double z[3] = {zd[0] + e[0], zd[1] + e[1], zd[2] + e[2]};
    return reference_->FollowsPlant() ? plant_->F(z, t, u) - f_zd : plant_->F(z, t, u);
  }
  // F(zd, t) under ud when the reference follows the plant, else 0 (not needed).
  double PlantAtReference(double t, const double* zd, const double* ud) const {
    return reference_->FollowsPlant() ? plant_->F(zd, t, ud) : 0.0;
  }
  double Disturbance(double t, const double* zd, const double* e) const {
    const double z[3] = {zd[0] + e[0], zd[1] + e[1], zd[2] + e[2]};
    return plant_->D(t, z);
  }

  void operator()(double t, const double* x, const double* u_cmd, double w, double* dx) const {
    Evaluate(t, x, u_cmd, w, nullptr, dx);
  }
  // The same with F(zd, t) supplied by the caller when it knows it (the rollout's reference tape), else nullptr.
  void Evaluate(double t, const double* x, const double* u_cmd, double w, const double* f_zd_given,
                double* dx) const {
    double zd[3], ud[2];
    reference_->Kinematics(t, x + 3, zd, ud);
    double u[2];
    Applied(x, u_cmd, u);
    const double z2 = zd[1] + x[1];
    dx[0] = u[0] - ud[0];
    dx[1] = u[1] - ud[1];
    const double f_zd = f_zd_given != nullptr ? *f_zd_given : PlantAtReference(t, zd, ud);
    dx[2] = Delta(t, zd, x, u, f_zd) + Disturbance(t, zd, x) + w + z2 * (u[0] - ud[0]) + x[1] * ud[0];
    if (num_reference_states_ > 0) reference_->StateDerivative(t, x + 3, zd, ud, f_zd, dx + 3);
    if (lag_) {
      double* da = dx + 3 + num_reference_states_;
      const double* a = x + 3 + num_reference_states_;
      for (int i = 0; i < 2; ++i) da[i] = inverse_tau_[i] > 0.0 ? (u_cmd[i] - a[i]) * inverse_tau_[i] : 0.0;
    }
  }

  const UnknownDynamics& plant() const { return *plant_; }
  const ReferenceTrajectory& reference() const { return *reference_; }

 private:
  const UnknownDynamics* plant_;
  const ReferenceTrajectory* reference_;
  int num_reference_states_;
  bool lag_ = false;
  double inverse_tau_[2] = {0.0, 0.0};
};

}  // namespace t3tune
