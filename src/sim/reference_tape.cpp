#include "reference_tape.hpp"

#include "t3tune/sim/rk4.hpp"

namespace t3tune {

bool ReferenceTape::Applies(const Scenario& scenario) {
  const ReferenceTrajectory& reference = *scenario.reference;
  if (!reference.FollowsPlant() || reference.NumStates() == 0 || scenario.integrator != Integrator::kRk4) return false;
  const long values = (static_cast<long>(scenario.NumSteps()) + 1) +
                      4L * static_cast<long>(scenario.NumSteps()) * scenario.SubstepsPerSample();
  return values <= kMaxValues;
}

ReferenceTape::ReferenceTape(const Scenario& scenario, const UnknownDynamics& plant)
    : plant_(scenario.plant),
      reference_(scenario.reference),
      ts_(scenario.ts),
      substeps_(scenario.SubstepsPerSample()),
      num_steps_(scenario.NumSteps()),
      num_samples_(scenario.NumSteps() + 1) {
  const ReferenceTrajectory& reference = *reference_;
  const int m = reference.NumStates();
  const size_t total = static_cast<size_t>(num_samples_) + 4 * static_cast<size_t>(num_steps_) * substeps_;
  values_.resize(total);
  outside_.resize(total);
  std::vector<double> stages;
  std::vector<uint8_t> stage_outside;
  stages.reserve(total - static_cast<size_t>(num_samples_));
  stage_outside.reserve(stages.capacity());
  auto evaluate = [&](double t, const double* s, double* zd, double* ud, uint8_t* outside) {
    reference.Kinematics(t, s, zd, ud);
    plant.ResetStatistics();
    const double f = plant.F(zd, t, ud);
    *outside = plant.ExtrapolationFraction() > 0.0 ? 1 : 0;
    return f;
  };
  auto rhs = [&](double t, const double* s, double* ds) {
    double zd[3], ud[2];
    uint8_t outside = 0;
    const double f = evaluate(t, s, zd, ud, &outside);
    stages.push_back(f);
    stage_outside.push_back(outside);
    reference.StateDerivative(t, s, zd, ud, f, ds);
  };
  double s[kMaxReferenceStates] = {0.0};
  reference.InitialStates(s);
  const double h = ts_ / substeps_;
  for (int k = 0; k <= num_steps_; ++k) {
    const double t = k * ts_;  // the rollout's grid
    double zd[3], ud[2];
    values_[static_cast<size_t>(k)] = evaluate(t, s, zd, ud, &outside_[static_cast<size_t>(k)]);
    if (k == num_steps_) break;
    for (int j = 0; j < substeps_; ++j) Rk4StepUpTo<kMaxReferenceStates>(rhs, t + j * h, h, s, m);
  }
  std::copy(stages.begin(), stages.end(), values_.begin() + num_samples_);
  std::copy(stage_outside.begin(), stage_outside.end(), outside_.begin() + num_samples_);
  plant.ResetStatistics();
}

bool ReferenceTape::Matches(const Scenario& scenario) const {
  return scenario.plant.get() == plant_.get() && scenario.reference.get() == reference_.get() &&
         scenario.ts == ts_ && scenario.SubstepsPerSample() == substeps_ && scenario.NumSteps() == num_steps_;
}

}  // namespace t3tune
