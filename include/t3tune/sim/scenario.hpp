// One closed-loop experiment: the plant (its unknown F + d), the reference, the start, the actuators, the
// noise, the horizon and the integrator.
//
//   Scenario s;                                   // the paper's case study: F, d of (61), its reference (62),
//                                                 // e(0) = [1, 0, 1], no noise, T = 10 s, Ts = dt = 1e-3 s, RK4
//   s.plant = std::make_shared<ExpressionPlant>("0.8*sin(z1) + 0.3*z2^2", "sin(0.1*_pi*t)");
//   s.reference = std::make_shared<LaneChangePath>(1.0, 1.0, 2.0, 5.0, 0.0, 0.0);
//   s.SetInitialState({0.0, 0.0, 0.0});           // absolute z(0), or SetInitialPose(...), or initial_error
//   std::string why;
//   if (!s.IsValid(&why)) ...                      // "Scenario::ts = 0; must be > 0"
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "t3tune/core/enum_names.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/dynamics/plant.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/dynamics/robot_chart.hpp"

namespace t3tune {

enum class Integrator { kRk4, kCvode };
inline constexpr EnumName<Integrator> kIntegratorNames[] = {{Integrator::kRk4, "rk4"}, {Integrator::kCvode, "cvode"}};
T3TUNE_ENUM_FUNCTIONS(Integrator, kIntegratorNames)

struct Scenario {
  PlantPtr plant = CaseStudyPlant();                  // F + d (shared; the simulator clones it per thread)
  ReferencePtr reference = CaseStudyReferencePtr();   // zd, ud
  // The start: either the initial error e(0) = z(0) - zd(0), or the absolute state z(0) (given directly or as
  // a pose in the reference's chart).
  bool initial_is_state = false;
  double initial_error[3] = {1.0, 0.0, 1.0};  // used when !initial_is_state (Table 1 of the paper)
  double initial_state[3] = {0.0, 0.0, 0.0};  // used when initial_is_state
  // First-order actuator lag per input: the applied u follows the commanded one with u' = (u_cmd - u) / tau,
  // starting at 0. 0 = no lag.
  double actuator_time_constant[2] = {0.0, 0.0};  // [s]
  double process_noise_variance = 0.0;      // w added to z3', held over each Ts
  double measurement_noise_variance = 0.0;  // added to each measured z_i, drawn at each sample
  std::uint64_t process_seed = 1;
  std::uint64_t measurement_seed = 2;
  double t_final = 10.0;  // T [s]
  double ts = 1e-3;       // control period; also the output grid
  double dt = 1e-3;       // RK4 step; Ts must be an integer multiple of it
  Integrator integrator = Integrator::kRk4;
  double cvode_rtol = 1e-10, cvode_atol = 1e-12;
  double divergence_bound = 1e4;  // |e| above this is divergence

  void SetInitialState(const std::array<double, 3>& z0);
  // Through the reference's chart; false (and *why) outside its domain.
  bool SetInitialPose(const Pose& pose, std::string* why);
  // e(0), from the reference's start when the start is an absolute state.
  std::array<double, 3> InitialError() const;

  bool HasActuatorLag() const { return actuator_time_constant[0] > 0.0 || actuator_time_constant[1] > 0.0; }
  int NumSteps() const;       // round(t_final / ts)
  int SubstepsPerSample() const;  // round(ts / dt)
  bool IsValid(std::string* why) const;
};

}  // namespace t3tune
