// The controller's immutable parameters: which parts are on, how they are composed, the gains, the FLS
// estimator and the sampling. Shared read-only between threads; the per-run numbers live in ControllerState.
//
//   ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
//   c.gains.Set("eta", 0.05);
//   c.SetEstimatorModel(ReadModelFile("identified.json"));   // seed the estimator with an identified model
//   std::string why;
//   if (!c.IsValid(&why)) ...                                  // "ControllerConfig::u_max = 0; must be > 0"
//
// Presets (docs/controller.md explains each):
//   paper   - the literal composition of the paper: u1 = u1d + u_op + u_c, u2 = u2d + u_c (paper (5)/(55)),
//             u_op single-input through u1 (paper (27)), compensator on sigma1 = e2 + e3 with Table 1's gains
//             (s/m = 2, delta = 0.001, eta = 0.1, eps = 0.001), adaptation driven by sigma1 with mu = 0.1.
//   default - the composition designed here (see docs/controller.md).
//   hold_manifold - the default composition steering e to the hold manifold (tracking_target hold_manifold)
//             with P = diag(4, 1, 100), q0 = 100, hold_tau = 0.2 s, hold_max = 0.6.
#pragma once

#include <string>
#include <vector>

#include "t3tune/core/enum_names.hpp"
#include "t3tune/control/controller_gains.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_layout.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {

enum class ControllerPreset { kPaper, kDefault, kHoldManifold };
inline constexpr EnumName<ControllerPreset> kControllerPresetNames[] = {
    {ControllerPreset::kDefault, "default"}, {ControllerPreset::kPaper, "paper"},
    {ControllerPreset::kHoldManifold, "hold_manifold"}};
T3TUNE_ENUM_FUNCTIONS(ControllerPreset, kControllerPresetNames)

// Signals the controller can compute from what it sees; the estimator's inputs are chosen by the model's
// input names (an FLS input named "e3" reads e3 = z3 - z3d, measured).
enum class ControllerSignal { kE1, kE2, kE3, kZ1, kZ2, kZ3, kSigma1, kSigma1Dot };
inline constexpr EnumName<ControllerSignal> kControllerSignalNames[] = {
    {ControllerSignal::kE1, "e1"}, {ControllerSignal::kE2, "e2"}, {ControllerSignal::kE3, "e3"},
    {ControllerSignal::kZ1, "z1"}, {ControllerSignal::kZ2, "z2"}, {ControllerSignal::kZ3, "z3"},
    {ControllerSignal::kSigma1, "sigma1"}, {ControllerSignal::kSigma1Dot, "sigma1_dot"}};
T3TUNE_ENUM_FUNCTIONS(ControllerSignal, kControllerSignalNames)

// What the FLS estimates. kErrorDynamics: Delta = F(z) - F(zd) + d (docs/definitions.md, "Plant and reference"; the default).
// kPlant: F(z) + d, as an identified model of a log does; Delta_hat = FLS - F(zd), F(zd) = zd3' - zd2 * u1d.
enum class EstimatorTarget { kErrorDynamics, kPlant };
inline constexpr EnumName<EstimatorTarget> kEstimatorTargetNames[] = {
    {EstimatorTarget::kErrorDynamics, "error_dynamics"}, {EstimatorTarget::kPlant, "plant"}};
T3TUNE_ENUM_FUNCTIONS(EstimatorTarget, kEstimatorTargetNames)

// The error signal s of the adaptation law w <- w + mu * s * xi * Ts (docs/definitions.md, "Online adaptation").
// kSlidingVariable: sigma1 (the paper). kPredictionError: e3 - e3_hat of the controller's own e3 observer.
// kTrackingError: (P e)_3, the Lyapunov-based law.
enum class AdaptationSignal { kSlidingVariable, kPredictionError, kTrackingError };
inline constexpr EnumName<AdaptationSignal> kAdaptationSignalNames[] = {
    {AdaptationSignal::kPredictionError, "prediction_error"},
    {AdaptationSignal::kSlidingVariable, "sliding_variable"},
    {AdaptationSignal::kTrackingError, "tracking_error"}};
T3TUNE_ENUM_FUNCTIONS(AdaptationSignal, kAdaptationSignalNames)

// Which inputs the optimal (Sontag) law uses: both (multi-input, b is a 1x2 row) or u1 only (paper (27)).
enum class OptimalInputs { kBoth, kU1 };
inline constexpr EnumName<OptimalInputs> kOptimalInputsNames[] = {
    {OptimalInputs::kBoth, "both"}, {OptimalInputs::kU1, "u1"}};
T3TUNE_ENUM_FUNCTIONS(OptimalInputs, kOptimalInputsNames)

// Where the compensator output u_c goes: the channel it acts on. With couple_u1 (paper (5)/(55)) a
// compensator on u2 is also added to u1.
enum class CompensatorChannel { kU1, kU2 };
inline constexpr EnumName<CompensatorChannel> kCompensatorChannelNames[] = {
    {CompensatorChannel::kU1, "u1"}, {CompensatorChannel::kU2, "u2"}};
T3TUNE_ENUM_FUNCTIONS(CompensatorChannel, kCompensatorChannelNames)

// How sigma1' is obtained from measured signals. kFiltered: first-order filtered backward difference of the
// measured sigma1 (time constant deriv_tau). kModel: c . e_hat', the error dynamics with Delta_hat and the
// inputs currently applied.
enum class SigmaDotSource { kFiltered, kModel };
inline constexpr EnumName<SigmaDotSource> kSigmaDotSourceNames[] = {
    {SigmaDotSource::kModel, "model"}, {SigmaDotSource::kFiltered, "filtered"}};
T3TUNE_ENUM_FUNCTIONS(SigmaDotSource, kSigmaDotSourceNames)

// The point the optimal part and the compensator steer the error to (docs/controller.md, "The hold-manifold
// law"). kZero: e* = 0. kHoldManifold: e* = kappa (j1, j2 + u1d, j3), the minimum-norm zero of the linear model
// h(e) = h0 + j . e of the e3 drift h = Delta_hat + e2 u1d, with h0 read from the estimate at the measured e
// and low-pass filtered (gain `hold_tau`); the gradient j = (hold_j1, hold_j2 + u1d, hold_j3) is a design gain.
enum class TrackingTarget { kZero, kHoldManifold };
inline constexpr EnumName<TrackingTarget> kTrackingTargetNames[] = {
    {TrackingTarget::kZero, "zero"}, {TrackingTarget::kHoldManifold, "hold_manifold"}};
T3TUNE_ENUM_FUNCTIONS(TrackingTarget, kTrackingTargetNames)

// Which parts are on (docs/definitions.md, "Controller": each can be switched off).
struct ControllerParts {
  bool feedforward = true;   // u = ud + ...
  bool optimal = true;       // Sontag/HJB law
  bool compensator = true;   // integral terminal sliding mode
  bool estimator = true;     // use Delta_hat (off: Delta_hat = 0)
  bool adaptation = true;    // adapt the FLS consequents online (off: fixed, e.g. identified, model)
  bool saturation = true;    // |u_i| <= u_max
};

// The FLS used as estimator, with its structure precomputed and its inputs resolved to controller signals.
// The consequents stored here are the initial values; the adapted ones live in ControllerState.
struct EstimatorModel {
  FlsModel model;
  FlsLayout layout;
  FlsFlatParameters flat;  // centres and widths are read from here; rules are the initial consequents
  std::vector<ControllerSignal> inputs;

  EstimatorModel();
  // Throws InputError when an input name is not a ControllerSignal or the model is invalid.
  explicit EstimatorModel(const FlsModel& m);
};

// The estimator of the presets: T3, K = 3 default slices, inputs (e1, e3), 5 MFs each on [-2, 2],
// zero consequents.
FlsModel DefaultEstimatorModel(FlsType type = FlsType::kT3);

struct ControllerConfig {
  ControllerPreset preset = ControllerPreset::kDefault;
  ControllerParts parts;
  ControllerGains gains;
  OptimalInputs optimal_inputs = OptimalInputs::kBoth;
  CompensatorChannel compensator_channel = CompensatorChannel::kU1;
  bool couple_u1 = false;            // paper (5)/(55): u1 also receives the u2 compensator
  bool compensator_zeta = false;     // include the zeta' term of paper (54) (zeta from the measured sigma1')
  // Divide u_c by its input gain g_c = d sigma1' / d u_c (c1 + c3 z2 on u1; c2 [+ c1 + c3 z2] on u2), so that
  // u_c reaches sigma1' with gain 1 as paper (54) assumes; |g_c| is kept >= gain `uc_gain_guard`.
  bool compensator_normalised = false;
  TrackingTarget tracking_target = TrackingTarget::kZero;
  bool anti_windup = true;           // freeze the compensator integrator while its channel saturates outward
  SigmaDotSource sigma_dot_source = SigmaDotSource::kModel;
  AdaptationSignal adaptation_signal = AdaptationSignal::kPredictionError;
  EstimatorTarget estimator_target = EstimatorTarget::kErrorDynamics;
  EstimatorModel estimator;
  double ts = 1e-3;     // control period [s]; the inputs are held over it
  double u_max = 10.0;  // symmetric limit |u_i| <= u_max

  void SetEstimatorModel(const FlsModel& m) { estimator = EstimatorModel(m); }
  // "ControllerConfig::ts = 0; must be > 0", gain bounds, estimator validity.
  bool IsValid(std::string* why) const;
};

ControllerConfig MakeControllerConfig(ControllerPreset preset);

// False for a gain that only one optional law reads while that law is off: uc_gain_guard without
// compensator_normalised, hold_* without tracking_target hold_manifold. Files list every gain in use (the
// others may be left out and then keep their defaults), so files written before these laws existed still load.
bool GainInUse(const ControllerConfig& config, GainId id);

}  // namespace t3tune
