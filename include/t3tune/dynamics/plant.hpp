// The simulated robot in chained form, and the part of it the controller does not know:
//
//   z1' = u1,   z2' = u2,   z3' = F(z, t) + z2 u1 + d(t, z) + w(t)      (w: process noise, added by the simulator)
//
// UnknownDynamics is F + d. Implementations: BuiltinPlant (the paper's case study and two test plants),
// ExpressionPlant (formulas, muParser), ModelPlant (an identified FLS model file); a library user derives
// their own. The controller never sees this object (control/controller.hpp); the simulator and data tools do.
//
// Contract: F, D and FDifference are const but may update per-instance scratch (a formula's variable slots,
// extrapolation counters), so one instance serves one thread: the simulator calls Clone() once per thread
// and per scenario. They never allocate and never throw; a non-finite value is the simulator's business
// (it ends the rollout as diverged).
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace t3tune {

class UnknownDynamics {
 public:
  virtual ~UnknownDynamics() = default;

  // F(z, t); u: the inputs held over the current control period (formulas may read them).
  virtual double F(const double* z, double t, const double* u) const = 0;
  // d(t, z).
  virtual double D(double t, const double* z) const = 0;
  // F(zd + e, t) - F(zd, t). Override where a closed form keeps the difference exact when zd is large, and
  // say so with HasExactDifference (the simulator then uses it instead of subtracting two evaluations).
  virtual double FDifference(const double* zd, const double* e, double t, const double* u) const;
  virtual bool HasExactDifference() const { return false; }

  virtual std::unique_ptr<UnknownDynamics> Clone() const = 0;
  // The plant as its config block (the `scenario.plant` value of the config format), for summaries and
  // tuned results; reading it back gives the same plant.
  virtual nlohmann::json Describe() const = 0;

  // Share of F evaluations since the last ResetStatistics() whose input lay outside the region the plant is
  // defined on (a model plant's training range, where its inputs are clamped); < 0: not applicable.
  virtual double ExtrapolationFraction() const { return -1.0; }
  virtual void ResetStatistics() const {}
  // Counts `calls` evaluations made for this plant elsewhere, `outside` of them outside its region, into the
  // statistics (the simulator's recorded F along the reference stands in for evaluations it did not repeat).
  virtual void CountEvaluations(long /*calls*/, long /*outside*/) const {}
};

// The shared, immutable description a Scenario holds; the simulator clones it per thread.
using PlantPtr = std::shared_ptr<const UnknownDynamics>;

}  // namespace t3tune
