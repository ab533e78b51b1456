// The built-in unknown dynamics, by name (the paper's case study and two plants for tests and datasets):
//   F: "case_study"  z1 + z2^2 + z3          (the paper's (61))
//      "mild"        sin(z1) + 0.5*z2^2 - 0.3*z1*z2 + 0.5*tanh(z3)   (bounded growth)
//      "zero"        0
//   d: "case_study"  sin(0.1*pi*t)
//      "zero"        0
#pragma once

#include "t3tune/dynamics/chained_plant.hpp"
#include "t3tune/dynamics/plant.hpp"

namespace t3tune {

class BuiltinPlant final : public UnknownDynamics {
 public:
  explicit BuiltinPlant(ChainedPlant plant = ChainedPlant()) : plant_(plant) {}
  double F(const double* z, double, const double*) const override { return plant_.F(z); }
  double D(double t, const double*) const override { return plant_.D(t); }
  double FDifference(const double* zd, const double* e, double, const double*) const override {
    return plant_.FDifference(zd, e);
  }
  std::unique_ptr<UnknownDynamics> Clone() const override { return std::make_unique<BuiltinPlant>(plant_); }
  nlohmann::json Describe() const override;
  const ChainedPlant& plant() const { return plant_; }

 private:
  ChainedPlant plant_;
};

// The paper's case study, shared (what a Scenario without a plant simulates).
const PlantPtr& CaseStudyPlant();

}  // namespace t3tune
