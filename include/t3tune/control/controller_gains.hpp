// Every tunable number of the controller (docs/definitions.md, "Controller"), addressed by name so the tuner, tuning specs, configs
// and parameter files can list them.
//
//   ControllerGains g;                          // in-class defaults = the `default` preset's values
//   g.Set("eta", 0.2);                          // InputError "gain 'eta' = -1 out of range [1e-06, 1000]"
//   double mu = g.Get("mu");                    // InputError "unknown gain 'x'"
//   for (const GainInfo& info : ControllerGainInfo()) { ... info.name, info.lower, info.upper ... }
//   double eta = g[GainId::kEta];              // fast, used inside the controller step
//
// Units: the controller works in error coordinates e = z - zd (same units as z), inputs u in the units of z'.
// `log_scale` marks gains that span decades (a tuner should search log(value)); such gains have lower > 0.
// The P matrix of the control-Lyapunov function is parameterised by its Cholesky factor L (P = L L^T) with a
// strictly positive diagonal, so every point inside the bounds gives a positive definite P.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace t3tune {

enum class GainId : int {
  // Optimal part (Sontag/HJB law, paper (29)): P = L L^T, L lower triangular.
  kL11, kL21, kL22, kL31, kL32, kL33,
  kQ0,            // state cost q(e) = q0 * |e|^2
  kBReg,          // b b^T + b_reg in the Sontag denominator (0 in the paper; keeps the law finite as b -> 0)
  // Compensator (integral terminal sliding mode, paper (40)-(54)); sigma1 = c1 e1 + c2 e2 + c3 e3.
  kC1, kC2, kC3,
  kEta,           // switching gain of sgn(kappa)
  kEps,           // linear gain of kappa
  kDelta,         // kappa = sigma1 + delta * sig(sigma1')^(s/m)   (Table 1's "kappa" = 0.001)
  kSOverM,        // s/m in (1, 2]; 2 (Table 1) turns the last term into a relay
  kSgnWidth,      // boundary layer of sgn(kappa): sgn(x) -> clamp(x / width, -1, 1)
  kDerivTau,      // time constant [s] of the first-order filter on the numerical derivative of sigma1
  kUc1Init, kUc2Init,  // initial values of the compensator integrator of u1 and u2 (Table 1: -5, -1)
  kUcGainGuard,   // smallest |input gain| the normalised compensator divides by
  // Hold-manifold target (tracking_target: hold_manifold): gradient (j1, j2 + u1d, j3) of the linear model of
  // the e3 drift, and the time constant [s] of the filter on its offset.
  kHoldJ1, kHoldJ2, kHoldJ3, kHoldTau,
  kHoldMax,       // |e*| is kept <= hold_max (the manifold is only trusted near e = 0)
  // Estimator adaptation (docs/definitions.md, "Online adaptation").
  kMu,            // learning rate
  kObserverGain,  // L of the e3 observer whose prediction error can drive the adaptation [1/s]
  kWMax,          // projection: every consequent kept in [-w_max, w_max]
  kNumGains
};

constexpr int kNumGains = static_cast<int>(GainId::kNumGains);

struct GainInfo {
  GainId id;
  const char* name;
  double default_value;  // the `default` preset's value
  double lower, upper;   // inclusive bounds
  bool log_scale;
  const char* description;
};

// All gains in GainId order; the table is static (safe to call from any thread).
const std::vector<GainInfo>& ControllerGainInfo();
const GainInfo& ControllerGainInfo(GainId id);
// Returns false when `name` is not a gain.
bool StringToGainId(const std::string& name, GainId* id);
const char* GainIdToString(GainId id);

class ControllerGains {
 public:
  ControllerGains();  // every gain at its default

  double operator[](GainId id) const { return values_[static_cast<size_t>(id)]; }
  // Throws InputError for an unknown name or a value outside [lower, upper] (or not finite).
  double Get(const std::string& name) const;
  void Set(const std::string& name, double value);
  void Set(GainId id, double value);
  // No range check: for presets whose literal values must be kept exactly (still finite).
  void SetUnchecked(GainId id, double value) { values_[static_cast<size_t>(id)] = value; }

  const std::array<double, kNumGains>& values() const { return values_; }
  bool operator==(const ControllerGains& o) const { return values_ == o.values_; }

 private:
  std::array<double, kNumGains> values_;
};

}  // namespace t3tune
