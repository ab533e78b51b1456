// One closed-loop experiment: plant variant, initial error, noise, horizon and integrator.
//
//   Scenario s;                                   // the case study: F, d of SPEC section 1, e(0) = [1, 0, 1],
//                                                 // no noise, T = 10 s, Ts = dt = 1e-3 s, RK4
//   s.measurement_noise_variance = 0.05;
//   s.measurement_seed = 7;
//   std::string why;
//   if (!s.IsValid(&why)) ...                      // "Scenario::ts = 0; must be > 0"
#pragma once

#include <cstdint>
#include <string>

#include "t3tune/dynamics/chained_plant.hpp"

namespace t3tune {

enum class Integrator { kRk4, kCvode };
const char* IntegratorToString(Integrator i);  // "rk4", "cvode"
bool StringToIntegrator(const std::string& name, Integrator* i);

struct Scenario {
  double initial_error[3] = {1.0, 0.0, 1.0};  // e(0) = z(0) - zd(0), zd(0) = 0 (Table 1)
  PlantFunction function = PlantFunction::kCaseStudy;
  Disturbance disturbance = Disturbance::kCaseStudy;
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

  int NumSteps() const;       // round(t_final / ts)
  int SubstepsPerSample() const;  // round(ts / dt)
  bool IsValid(std::string* why) const;
};

}  // namespace t3tune
