// A closed-loop rollout: plant (error coordinates) + reference + noise + the sampled controller, integrated
// with RK4 or CVODE, returning the SPEC section 5 metrics.
//
//   ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
//   Scenario scenario;                                 // the case study
//   RolloutWorkspace ws(config);                       // one per thread; reused across rollouts
//   RolloutResult r = Simulate(config, scenario, &ws); // r.status, r.metrics
//   Trajectory traj;  Simulate(config, scenario, &ws, &traj);   // also record every grid point
//
// Thread safety: Simulate only reads config and scenario and writes *ws (and *trajectory); run rollouts in
// parallel with one workspace per thread. Same config + scenario -> bit-identical results (the noise comes
// from the scenario's seeds through GaussianNoise). Never throws for numerical trouble: a non-finite state
// or input, |e| above the scenario's bound, or an integrator failure ends the rollout with
// status kDiverged, a reason, and metrics over the samples before it (finite). Invalid arguments (a
// scenario failing IsValid, a workspace built for an estimator of another size) throw std::invalid_argument.
#pragma once

#include <memory>
#include <string>

#include "t3tune/control/controller.hpp"
#include "t3tune/sim/metrics.hpp"
#include "t3tune/sim/scenario.hpp"
#include "t3tune/sim/trajectory.hpp"

namespace t3tune {

enum class RolloutStatus { kOk, kDiverged };
const char* RolloutStatusToString(RolloutStatus s);  // "ok", "diverged"

struct RolloutResult {
  RolloutStatus status = RolloutStatus::kOk;
  std::string reason;          // empty when ok, e.g. "|e| = 1.2e4 > bound 1e4 at t = 3.2"
  double diverged_time = 0.0;  // time of the failing sample (T when ok)
  RolloutMetrics metrics;
  long rhs_evaluations = 0;    // right-hand-side calls (both integrators)
  bool diverged() const { return status == RolloutStatus::kDiverged; }
};

class CvodeStepper;  // src/sim/cvode_stepper.hpp

class RolloutWorkspace {
 public:
  explicit RolloutWorkspace(const ControllerConfig& config);
  ~RolloutWorkspace();
  RolloutWorkspace(const RolloutWorkspace&) = delete;
  RolloutWorkspace& operator=(const RolloutWorkspace&) = delete;

  ControllerState state;
  ControllerWorkspace controller;
  std::unique_ptr<CvodeStepper> cvode;  // created on first CVODE rollout
};

RolloutResult Simulate(const ControllerConfig& config, const Scenario& scenario, RolloutWorkspace* ws,
                       Trajectory* trajectory = nullptr);

}  // namespace t3tune
