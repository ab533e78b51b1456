// One sampled controller step: measured states + reference -> inputs held over the next control period.
//
//   ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);   // immutable, shareable
//   ControllerState state(config);          // per run: integrators, filters, adapted FLS consequents
//   ControllerWorkspace ws(config);         // per thread: scratch space; no allocation inside Step
//   ControllerInput in;                     // t, measured z, reference sample
//   ControllerOutput out = Step(config, in, &state, &ws);   // out.u[0], out.u[1]
//
// The controller only ever sees ControllerInput: measured (noisy) states z, the reference zd and its
// derivatives, ud and its derivatives, and the time. There is no way to pass it F, d or the noise.
// Step is a plain, deterministic sequence of arithmetic on (config, input, state): the same inputs give the
// same bits, and it keeps no hidden or global state (the generated C code mirrors it line by line).
// Call it at t = 0, Ts, 2 Ts, ...: it returns u_k and advances the state to the next sample.
#pragma once

#include <vector>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/dynamics/reference_sample.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"

namespace t3tune {

struct ControllerInput {
  double t = 0.0;
  double z[3] = {0.0, 0.0, 0.0};  // measured states
  ReferenceSample ref;
};

struct ControllerOutput {
  double u[2] = {0.0, 0.0};     // applied (after saturation)
  double u_ff[2] = {0.0, 0.0};  // feedforward part
  double u_op[2] = {0.0, 0.0};  // optimal part
  double u_c[2] = {0.0, 0.0};   // compensator part (as added to each channel)
  double e[3] = {0.0, 0.0, 0.0};  // measured error z - zd
  double fhat = 0.0;            // Delta_hat, the estimate of F(z) - F(zd) + d
  double e_target[3] = {0.0, 0.0, 0.0};  // e*, the point the law steers e to (0 unless hold_manifold)
  double uc_gain = 1.0;         // the compensator's input gain as divided by (1 unless normalised)
  double sigma1 = 0.0, sigma1_dot = 0.0, kappa = 0.0;
  bool saturated = false;       // some channel was clipped
};

// Everything that evolves during a run. Sized from the config once; Reset() restores the initial values
// without allocating.
struct ControllerState {
  double uc = 0.0;               // compensator integrator
  double sigma1_prev = 0.0;      // for the filtered derivative
  double sigma1_dot = 0.0;       // filter state
  double zeta_prev = 0.0;
  double e3_hat = 0.0;           // observer of e3 (prediction-error adaptation)
  double hold_offset = 0.0;      // filtered offset h0 of the hold-manifold target
  double u_prev[2] = {0.0, 0.0}; // inputs currently applied (held from the previous step)
  bool started = false;          // false before the first Step
  std::vector<double> wbar, wlow;  // adapted FLS consequents

  ControllerState() = default;
  explicit ControllerState(const ControllerConfig& config) { Reset(config); }
  void Reset(const ControllerConfig& config);
};

// Scratch space for the FLS evaluation; one per thread. It fits every config whose estimator has the same
// structure (inputs, MFs per input, rules, levels) as the one it was built for, e.g. any gains.
class ControllerWorkspace {
 public:
  explicit ControllerWorkspace(const ControllerConfig& config);
  bool Fits(const ControllerConfig& config) const;
  FlsWorkspace<double> fls;
  FlsRegressor<double> regressor;
  std::vector<double> x;  // FLS inputs

 private:
  std::vector<int> mfs_;
  int num_levels_;
};

// `ws` must fit `config` (ws->Fits(config)); Simulate checks it once per rollout.
ControllerOutput Step(const ControllerConfig& config, const ControllerInput& in, ControllerState* state,
                      ControllerWorkspace* ws);

}  // namespace t3tune
