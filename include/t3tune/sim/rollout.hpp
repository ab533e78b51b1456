// A closed-loop rollout: plant (error coordinates, sim/error_dynamics.hpp) + reference + noise + the sampled
// controller, integrated with RK4 or CVODE, returning the metrics of sim/metrics.hpp.
//
//   ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
//   Scenario scenario;                                 // the case study
//   RolloutWorkspace ws(config);                       // one per thread; reused across rollouts
//   RolloutResult r = Simulate(config, scenario, &ws); // r.status, r.metrics
//   Trajectory traj;  Simulate(config, scenario, &ws, &traj);   // also record every grid point
//
//   MyController c;  LoopWorkspace lw;                 // any Controller (control/controller_interface.hpp)
//   RolloutResult r2 = Simulate(&c, scenario, &lw);
//
// Thread safety: Simulate only reads config and scenario and writes *ws (and *trajectory); run rollouts in
// parallel with one workspace per thread. Same config + scenario -> bit-identical results (the noise comes
// from the scenario's seeds through GaussianNoise). Never throws for numerical trouble: a non-finite state
// or input (a formula's NaN included), |e| above the scenario's bound, leaving the reference chart's domain
// (a path reference), or an integrator failure ends the rollout with
// status kDiverged, a reason, and metrics over the samples before it (finite). Invalid arguments (a
// scenario failing IsValid, a workspace built for an estimator of another size) throw std::invalid_argument.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "t3tune/core/cancel.hpp"
#include "t3tune/core/enum_names.hpp"
#include "t3tune/control/controller.hpp"
#include "t3tune/control/controller_interface.hpp"
#include "t3tune/sim/metrics.hpp"
#include "t3tune/sim/scenario.hpp"
#include "t3tune/sim/trajectory.hpp"

namespace t3tune {

enum class RolloutStatus { kOk, kDiverged };
inline constexpr EnumName<RolloutStatus> kRolloutStatusNames[] = {
    {RolloutStatus::kOk, "ok"}, {RolloutStatus::kDiverged, "diverged"}};
T3TUNE_ENUM_FUNCTIONS(RolloutStatus, kRolloutStatusNames)

struct RolloutResult {
  RolloutStatus status = RolloutStatus::kOk;
  std::string reason;          // empty when ok, e.g. "|e| = 1.2e4 > bound 1e4 at t = 3.2"
  double diverged_time = 0.0;  // time of the failing sample (T when ok)
  RolloutMetrics metrics;
  long rhs_evaluations = 0;    // right-hand-side calls (both integrators)
  // A model plant's share of evaluations outside its training range (clamped); -1 for other plants.
  double model_extrapolation = -1.0;
  bool diverged() const { return status == RolloutStatus::kDiverged; }
};

class CvodeStepper;   // src/sim/cvode_stepper.hpp
class ReferenceTape;  // src/sim/reference_tape.hpp

// What one thread reuses across rollouts: its copy of the scenario's plant and the CVODE stepper.
class LoopWorkspace {
 public:
  LoopWorkspace();
  virtual ~LoopWorkspace();
  LoopWorkspace(const LoopWorkspace&) = delete;
  LoopWorkspace& operator=(const LoopWorkspace&) = delete;

  // This thread's copy of the scenario's plant, cloned when the scenario's plant changes.
  const UnknownDynamics& PlantFor(const Scenario& scenario);
  // For a reference that follows the plant (the case study) under RK4: F(zd) recorded on the first rollout of a
  // scenario and read back by the next ones (the same bits, the same model_extrapolation; the last
  // kMaxTapes scenarios are kept). False: F(zd) is evaluated live on every rollout.
  bool use_reference_tape = true;
  static constexpr size_t kMaxTapes = 8;
  ReferenceTape* TapeFor(const Scenario& scenario, const UnknownDynamics& plant);
  std::unique_ptr<CvodeStepper> cvode;  // created on first CVODE rollout
  // Set by the caller to stop a long rollout: polled once per control period, Simulate then throws Cancelled
  // (core/cancel.hpp). Null: never.
  const std::atomic<bool>* cancel = nullptr;

 private:
  PlantPtr source_;  // held, so that its address cannot be reused by another plant while cached
  std::unique_ptr<UnknownDynamics> plant_;
  std::vector<std::unique_ptr<ReferenceTape>> tapes_;  // most recently used last
};

// The workspace of the project's controller given by its config (the tuner's rollouts: no copy of the config).
class RolloutWorkspace : public LoopWorkspace {
 public:
  explicit RolloutWorkspace(const ControllerConfig& config);
  ~RolloutWorkspace() override;

  ControllerState state;
  ControllerWorkspace controller;
};

RolloutResult Simulate(const ControllerConfig& config, const Scenario& scenario, RolloutWorkspace* ws,
                       Trajectory* trajectory = nullptr);
// Any controller: Reset() is called first, then Step() once per control period.
RolloutResult Simulate(Controller* controller, const Scenario& scenario, LoopWorkspace* ws,
                       Trajectory* trajectory = nullptr);

}  // namespace t3tune
