// Open-loop simulation of the plant in its own coordinates z (the `replay` command): inputs u1, u2 given at
// increasing times t_k and held over [t_k, t_{k+1}); the state is reported at every t_k (z at t_0 is z0).
//
//   OpenLoopResult r = SimulateOpenLoop(plant, z0, t, u1, u2, options);   // r.z[k][i]
//
// Numerical failure (a non-finite state, a CVODE error) is reported in r.ok / r.reason, never thrown;
// mismatched sizes or non-increasing times throw std::invalid_argument.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "t3tune/dynamics/plant.hpp"
#include "t3tune/sim/scenario.hpp"

namespace t3tune {

struct OpenLoopOptions {
  Integrator integrator = Integrator::kRk4;
  double dt = 1e-3;  // RK4: each interval is split into ceil((t_{k+1} - t_k) / dt) equal steps
  double rtol = 1e-10, atol = 1e-12;  // CVODE
};

struct OpenLoopResult {
  bool ok = true;
  std::string reason;
  std::vector<std::array<double, 3>> z;  // one per input time (up to the failure)
  long rhs_evaluations = 0;
};

OpenLoopResult SimulateOpenLoop(const UnknownDynamics& plant, const double* z0, const std::vector<double>& t,
                                const std::vector<double>& u1, const std::vector<double>& u2,
                                const OpenLoopOptions& options);

}  // namespace t3tune
