#include "t3tune/sim/scenario.hpp"

#include <cmath>
#include <sstream>

#include "t3tune/core/atomic_file.hpp"

namespace t3tune {

void Scenario::SetInitialState(const std::array<double, 3>& z0) {
  initial_is_state = true;
  for (int i = 0; i < 3; ++i) initial_state[i] = z0[i];
}

bool Scenario::SetInitialPose(const Pose& pose, std::string* why) {
  std::array<double, 3> z{};
  if (!reference->Chart().PoseToChained(pose, z.data(), why)) return false;
  SetInitialState(z);
  return true;
}

std::array<double, 3> Scenario::InitialError() const {
  if (!initial_is_state) return {initial_error[0], initial_error[1], initial_error[2]};
  double s[kMaxReferenceStates] = {};
  reference->InitialStates(s);
  double zd[3], ud[2];
  reference->Kinematics(0.0, s, zd, ud);
  return {initial_state[0] - zd[0], initial_state[1] - zd[1], initial_state[2] - zd[2]};
}

int Scenario::NumSteps() const { return static_cast<int>(std::llround(t_final / ts)); }

int Scenario::SubstepsPerSample() const { return static_cast<int>(std::llround(ts / dt)); }

bool Scenario::IsValid(std::string* why) const {
  std::ostringstream os;
  auto positive = [&](const char* name, double v) {
    if (os.tellp() == 0 && !(std::isfinite(v) && v > 0.0)) os << "Scenario::" << name << " = " << FormatDouble(v) << "; must be > 0";
  };
  positive("t_final", t_final);
  positive("ts", ts);
  positive("dt", dt);
  positive("cvode_rtol", cvode_rtol);
  positive("cvode_atol", cvode_atol);
  positive("divergence_bound", divergence_bound);
  if (os.tellp() == 0 && (plant == nullptr || reference == nullptr)) os << "Scenario: no plant or no reference";
  for (int i = 0; i < 3 && os.tellp() == 0; ++i) {
    if (!std::isfinite(initial_error[i])) os << "Scenario::initial_error[" << i << "] is not finite";
    if (!std::isfinite(initial_state[i])) os << "Scenario::initial_state[" << i << "] is not finite";
  }
  for (int i = 0; i < 2 && os.tellp() == 0; ++i) {
    const double tau = actuator_time_constant[i];
    if (!(std::isfinite(tau) && tau >= 0.0)) {
      os << "Scenario::actuator_time_constant[" << i << "] = " << FormatDouble(tau) << "; must be >= 0";
    }
  }
  if (os.tellp() == 0 && t_final > reference->EndTime() + 1e-12) {
    os << "Scenario::t_final = " << FormatDouble(t_final) << " is past the reference's end at t = "
       << FormatDouble(reference->EndTime());
  }
  if (os.tellp() == 0 && !(process_noise_variance >= 0.0 && std::isfinite(process_noise_variance))) {
    os << "Scenario::process_noise_variance = " << FormatDouble(process_noise_variance) << "; must be >= 0";
  }
  if (os.tellp() == 0 && !(measurement_noise_variance >= 0.0 && std::isfinite(measurement_noise_variance))) {
    os << "Scenario::measurement_noise_variance = " << FormatDouble(measurement_noise_variance) << "; must be >= 0";
  }
  if (os.tellp() == 0) {
    if (std::fabs(NumSteps() * ts - t_final) > 1e-9 * t_final || NumSteps() < 1) {
      os << "Scenario::t_final = " << FormatDouble(t_final) << " is not a positive multiple of ts = " << FormatDouble(ts);
    } else if (SubstepsPerSample() < 1 || std::fabs(SubstepsPerSample() * dt - ts) > 1e-9 * ts) {
      os << "Scenario::ts = " << FormatDouble(ts) << " is not a multiple of dt = " << FormatDouble(dt);
    }
  }
  if (why != nullptr) *why = os.str();
  return os.tellp() == 0;
}

}  // namespace t3tune
