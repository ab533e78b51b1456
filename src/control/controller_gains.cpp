#include "t3tune/control/controller_gains.hpp"

#include <cmath>
#include <sstream>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {
namespace {

// Defaults are the `default` preset (docs/controller.md derives them); bounds are wide enough for tuning
// and narrow enough that every point is a meaningful controller.
const std::vector<GainInfo>& Table() {
  static const std::vector<GainInfo> table = {
      {GainId::kL11, "l11", 0.5, 1e-3, 1e3, true, "P = L L^T: L(1,1) > 0"},
      {GainId::kL21, "l21", 0.0, -1e3, 1e3, false, "P = L L^T: L(2,1)"},
      {GainId::kL22, "l22", 5.0, 1e-3, 1e3, true, "P = L L^T: L(2,2) > 0"},
      {GainId::kL31, "l31", 0.0, -1e3, 1e3, false, "P = L L^T: L(3,1)"},
      {GainId::kL32, "l32", 0.0, -1e3, 1e3, false, "P = L L^T: L(3,2)"},
      {GainId::kL33, "l33", 3.0, 1e-3, 1e3, true, "P = L L^T: L(3,3) > 0"},
      {GainId::kQ0, "q0", 10.0, 1e-6, 1e6, true, "state cost q(e) = q0 |e|^2 of the optimal law"},
      {GainId::kBReg, "b_reg", 0.01, 1e-12, 1e3, true, "regularisation of b b^T in the Sontag denominator"},
      {GainId::kC1, "c1", 0.0, -10.0, 10.0, false, "sliding variable sigma1 = c1 e1 + c2 e2 + c3 e3"},
      {GainId::kC2, "c2", 0.0, -10.0, 10.0, false, "sliding variable weight of e2"},
      {GainId::kC3, "c3", 1.0, -10.0, 10.0, false, "sliding variable weight of e3"},
      {GainId::kEta, "eta", 0.1, 1e-6, 1e3, true, "switching gain of sgn(kappa)"},
      {GainId::kEps, "eps", 0.1, 1e-6, 1e3, true, "linear gain of kappa"},
      {GainId::kDelta, "delta", 1.0, 1e-6, 10.0, true, "kappa = sigma1 + delta sig(sigma1')^(s/m)"},
      {GainId::kSOverM, "s_over_m", 5.0 / 3.0, 1.01, 2.0, false, "terminal exponent s/m in (1, 2]"},
      {GainId::kSgnWidth, "sgn_width", 0.05, 1e-9, 10.0, true, "boundary layer of sgn(kappa)"},
      {GainId::kDerivTau, "deriv_tau", 0.01, 1e-4, 1.0, true, "time constant of the sigma1' filter [s]"},
      {GainId::kUc1Init, "uc1_init", 0.0, -100.0, 100.0, false, "initial compensator integrator (u1)"},
      {GainId::kUc2Init, "uc2_init", 0.0, -100.0, 100.0, false, "initial compensator integrator (u2)"},
      {GainId::kUcGainGuard, "uc_gain_guard", 0.1, 1e-6, 10.0, true,
       "smallest |input gain| the normalised compensator divides by"},
      {GainId::kHoldJ1, "hold_j1", 1.0, -10.0, 10.0, false, "hold manifold: d h / d e1 of the drift model"},
      {GainId::kHoldJ2, "hold_j2", 1.0, -10.0, 10.0, false, "hold manifold: d h / d e2 minus u1d"},
      {GainId::kHoldJ3, "hold_j3", 1.0, -10.0, 10.0, false, "hold manifold: d h / d e3"},
      {GainId::kHoldTau, "hold_tau", 0.05, 1e-4, 10.0, true, "hold manifold: offset filter time constant [s]"},
      {GainId::kHoldMax, "hold_max", 1.0, 1e-3, 100.0, true, "hold manifold: largest |e*| (units of e)"},
      {GainId::kMu, "mu", 1000.0, 1e-6, 1e6, true, "adaptation learning rate"},
      {GainId::kObserverGain, "observer_gain", 20.0, 1e-3, 1e3, true, "e3 observer gain [1/s]"},
      {GainId::kWMax, "w_max", 50.0, 1e-3, 1e6, true, "projection bound of the consequents"},
  };
  return table;
}

std::string RangeMessage(const GainInfo& info, double value) {
  std::ostringstream os;
  os << "gain '" << info.name << "' = " << FormatDouble(value) << " out of range [" << FormatDouble(info.lower)
     << ", " << FormatDouble(info.upper) << "]";
  return os.str();
}

}  // namespace

const std::vector<GainInfo>& ControllerGainInfo() { return Table(); }

const GainInfo& ControllerGainInfo(GainId id) { return Table()[static_cast<size_t>(id)]; }

bool StringToGainId(const std::string& name, GainId* id) {
  for (const GainInfo& info : Table()) {
    if (name == info.name) {
      *id = info.id;
      return true;
    }
  }
  return false;
}

const char* GainIdToString(GainId id) { return ControllerGainInfo(id).name; }

ControllerGains::ControllerGains() {
  for (const GainInfo& info : Table()) values_[static_cast<size_t>(info.id)] = info.default_value;
}

double ControllerGains::Get(const std::string& name) const {
  GainId id;
  if (!StringToGainId(name, &id)) throw InputError("unknown gain '" + name + "'");
  return (*this)[id];
}

void ControllerGains::Set(const std::string& name, double value) {
  GainId id;
  if (!StringToGainId(name, &id)) throw InputError("unknown gain '" + name + "'");
  Set(id, value);
}

void ControllerGains::Set(GainId id, double value) {
  const GainInfo& info = ControllerGainInfo(id);
  if (!std::isfinite(value) || value < info.lower || value > info.upper) throw InputError(RangeMessage(info, value));
  values_[static_cast<size_t>(id)] = value;
}

}  // namespace t3tune
