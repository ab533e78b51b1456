// A reference trajectory of the chained form: at each time t the sample zd, zd', ud, ud' (reference_sample.hpp)
// the controller tracks, with zd1' = ud1, zd2' = ud2 and
//   zd3' = zd2 ud1                (a kinematic path of the robot: every PathReference), or
//   zd3' = F(zd, t) + zd2 ud1     (FollowsPlant(): the plant's own response to ud, the paper's case study).
// A reference may carry states the simulator integrates beside the error (the case study's zd3 depends on F);
// the simulator owns them, so one immutable reference serves every thread.
//
// Implementations: CaseStudyReference (below), PathReference (path_reference.hpp: line, lane_change, sinusoid,
// circle, table); a library user derives their own.
#pragma once

#include <cmath>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "t3tune/dynamics/chained_plant.hpp"
#include "t3tune/dynamics/plant.hpp"
#include "t3tune/dynamics/reference_sample.hpp"
#include "t3tune/dynamics/robot_chart.hpp"

namespace t3tune {

constexpr int kMaxReferenceStates = 2;

class ReferenceTrajectory {
 public:
  virtual ~ReferenceTrajectory() = default;

  // zd and ud at t, given the reference's integrated states s (what the simulator's right-hand side needs).
  virtual void Kinematics(double t, const double* s, double* zd, double* ud) const = 0;
  // The whole sample at t (what the controller receives), given f_zd = F(zd, t) under ud when FollowsPlant()
  // (else 0; the caller evaluates it, or takes it from the rollout's cache of the reference, sim/rollout.cpp).
  virtual ReferenceSample SampleGiven(double t, const double* s, double f_zd) const = 0;
  // The same, evaluating F of `plant` at zd.
  ReferenceSample Sample(double t, const double* s, const UnknownDynamics& plant) const {
    return SampleGiven(t, s, PlantAtReference(t, s, plant));
  }
  // F(zd, t) under ud when FollowsPlant(), else 0.
  double PlantAtReference(double t, const double* s, const UnknownDynamics& plant) const {
    if (!FollowsPlant()) return 0.0;
    double zd[3], ud[2];
    Kinematics(t, s, zd, ud);
    return plant.F(zd, t, ud);
  }

  virtual int NumStates() const { return 0; }  // <= kMaxReferenceStates
  virtual void InitialStates(double*) const {}
  // s' at t, with zd, ud from Kinematics; f_zd = F(zd, t) under ud when FollowsPlant() (else 0), evaluated
  // once by the caller for this and for the error dynamics.
  virtual void StateDerivative(double, const double*, const double*, const double*, double, double*) const {}
  virtual bool FollowsPlant() const { return false; }

  // The chart in which the robot's pose is read (trajectory columns x, y, theta).
  virtual const RobotChart& Chart() const { return XChart(); }
  // The last time the reference is defined (a table's last row); +inf for formulas.
  virtual double EndTime() const { return std::numeric_limits<double>::infinity(); }
  // The reference as its config block (the `scenario.reference` value), for summaries and tuned results.
  virtual nlohmann::json Describe() const = 0;
};

using ReferencePtr = std::shared_ptr<const ReferenceTrajectory>;

// The paper's reference (3)/(62): ud1 = exp(-5 t), ud2 = exp(-2 t), zd(0) = 0, zd3' = F(zd) + zd2 ud1. zd1, zd2
// and the inputs have closed forms; zd3 depends on F and is integrated (its own state, so its precision does
// not mix with the error's). For the case-study F, CaseStudyZ3d gives the closed form used by tests.
class CaseStudyReference final : public ReferenceTrajectory {
 public:
  static double U1d(double t) { return std::exp(-5.0 * t); }
  static double U2d(double t) { return std::exp(-2.0 * t); }
  static double Z1d(double t) { return -0.2 * std::expm1(-5.0 * t); }  // (1 - e^{-5t}) / 5
  static double Z2d(double t) { return -0.5 * std::expm1(-2.0 * t); }  // (1 - e^{-2t}) / 2
  // Closed form of zd3 for F = case study: zd3 = sum_j c_j (e^t - e^{-l_j t}) / (1 + l_j).
  static double CaseStudyZ3d(double t);

  void Kinematics(double t, const double* s, double* zd, double* ud) const override {
    ud[0] = U1d(t);
    ud[1] = U2d(t);
    zd[0] = Z1d(t);
    zd[1] = Z2d(t);
    zd[2] = s[0];
  }
  ReferenceSample SampleGiven(double t, const double* s, double f_zd) const override;
  int NumStates() const override { return 1; }
  void InitialStates(double* s) const override { s[0] = 0.0; }
  void StateDerivative(double, const double*, const double* zd, const double* ud, double f_zd,
                       double* ds) const override {
    ds[0] = f_zd + zd[1] * ud[0];
  }
  bool FollowsPlant() const override { return true; }
  nlohmann::json Describe() const override { return {{"kind", "case_study"}}; }
};

// The case-study reference, shared (what a Scenario without a reference tracks).
const ReferencePtr& CaseStudyReferencePtr();

}  // namespace t3tune
