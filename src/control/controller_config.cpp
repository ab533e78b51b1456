#include "t3tune/control/controller_config.hpp"

#include <cmath>
#include <sstream>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {

EstimatorModel::EstimatorModel() : EstimatorModel(DefaultEstimatorModel()) {}

EstimatorModel::EstimatorModel(const FlsModel& m) : model(m), layout(m), flat(m) {
  std::string why;
  if (!m.IsValid(&why)) throw InputError("estimator model: " + why);
  for (const FlsInput& in : m.inputs) {
    ControllerSignal s;
    if (!StringToControllerSignal(in.name, &s)) {
      throw InputError("estimator model: input '" + in.name +
                       "' is not a controller signal (" + ControllerSignalNames() + ")");
    }
    inputs.push_back(s);
  }
}

FlsModel DefaultEstimatorModel(FlsType type) {
  return FlsModel::MakeGrid(type, {"e1", "e3"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {5, 5});
}

bool ControllerConfig::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(ts > 0.0) || !std::isfinite(ts)) {
    os << "ControllerConfig::ts = " << FormatDouble(ts) << "; must be > 0";
  } else if (!(u_max > 0.0) || !std::isfinite(u_max)) {
    os << "ControllerConfig::u_max = " << FormatDouble(u_max) << "; must be > 0";
  } else if (static_cast<int>(estimator.layout.num_rules) != estimator.model.NumRules() ||
             estimator.inputs.size() != estimator.model.inputs.size()) {
    os << "ControllerConfig::estimator is inconsistent; build it with SetEstimatorModel";
  } else {
    for (const GainInfo& info : ControllerGainInfo()) {
      if (!std::isfinite(gains[info.id])) {
        os << "ControllerConfig::gains." << info.name << " is not finite";
        break;
      }
    }
  }
  if (why != nullptr) *why = os.str();
  return os.str().empty();
}

ControllerConfig MakeControllerConfig(ControllerPreset preset) {
  ControllerConfig c;
  c.preset = preset;
  if (preset == ControllerPreset::kDefault) return c;  // in-class defaults and GainInfo defaults
  if (preset == ControllerPreset::kHoldManifold) {
    // docs/controller.md ("The hold-manifold law"): the oracle benchmark's P with a lower q0 (no chattering),
    // a slow offset filter and a bounded target (robust to measurement noise).
    c.tracking_target = TrackingTarget::kHoldManifold;
    c.gains.Set(GainId::kL11, 2.0);
    c.gains.Set(GainId::kL22, 1.0);
    c.gains.Set(GainId::kL33, 10.0);
    c.gains.Set(GainId::kQ0, 100.0);
    c.gains.Set(GainId::kHoldTau, 0.2);
    c.gains.Set(GainId::kHoldMax, 0.6);
    return c;
  }
  // The paper's literal composition (docs/definitions.md, "Controller"; docs/controller.md): u1 = u1d + u_op + u_c,
  // u2 = u2d + u_c, u_op through u1 only, compensator on sigma1 = e2 + e3 with the zeta' term, sigma1' from
  // the model, adaptation by sigma1, Table 1's numbers.
  c.optimal_inputs = OptimalInputs::kU1;
  c.compensator_channel = CompensatorChannel::kU2;
  c.couple_u1 = true;
  c.compensator_zeta = true;
  c.anti_windup = false;
  c.sigma_dot_source = SigmaDotSource::kModel;
  c.adaptation_signal = AdaptationSignal::kSlidingVariable;
  c.estimator_target = EstimatorTarget::kErrorDynamics;
  c.SetEstimatorModel(FlsModel::MakeGrid(FlsType::kT3, {"sigma1", "sigma1_dot"}, {{-2.0, 2.0}, {-5.0, 5.0}}, {5, 5}));
  ControllerGains& g = c.gains;
  // P = diag(P1, P1, P2): Table 1's P1 = 1 weights the directly actuated e1, e2; P2 = 5 weights e3.
  g.SetUnchecked(GainId::kL11, 1.0);
  g.SetUnchecked(GainId::kL21, 0.0);
  g.SetUnchecked(GainId::kL22, 1.0);
  g.SetUnchecked(GainId::kL31, 0.0);
  g.SetUnchecked(GainId::kL32, 0.0);
  g.SetUnchecked(GainId::kL33, std::sqrt(5.0));
  g.SetUnchecked(GainId::kQ0, 1.0);
  g.SetUnchecked(GainId::kBReg, 1e-12);
  g.SetUnchecked(GainId::kC1, 0.0);
  g.SetUnchecked(GainId::kC2, 1.0);
  g.SetUnchecked(GainId::kC3, 1.0);
  g.SetUnchecked(GainId::kEta, 0.1);
  g.SetUnchecked(GainId::kEps, 0.001);
  g.SetUnchecked(GainId::kDelta, 0.001);
  g.SetUnchecked(GainId::kSOverM, 2.0);
  g.SetUnchecked(GainId::kSgnWidth, 1e-9);
  g.SetUnchecked(GainId::kUc1Init, -5.0);
  g.SetUnchecked(GainId::kUc2Init, -1.0);
  g.SetUnchecked(GainId::kMu, 0.1);
  g.SetUnchecked(GainId::kWMax, 1e6);
  return c;
}

bool GainInUse(const ControllerConfig& config, GainId id) {
  switch (id) {
    case GainId::kUcGainGuard: return config.compensator_normalised;
    case GainId::kHoldJ1:
    case GainId::kHoldJ2:
    case GainId::kHoldJ3:
    case GainId::kHoldTau:
    case GainId::kHoldMax: return config.tracking_target == TrackingTarget::kHoldManifold;
    default: return true;
  }
}

}  // namespace t3tune
