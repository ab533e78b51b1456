// An identified FLS model as the plant's F + d: F(z, t) = model(inputs), d = 0, where the model's inputs are
// named z1, z2, z3 or t (the output of `t3tune identify` in the plant frame predicts z3' - z2 u1 = F + d).
// Inputs outside a model input's centre range are clamped, as the evaluator does; ExtrapolationFraction()
// reports how often that happened.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "t3tune/dynamics/plant.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_layout.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {

class ModelPlant final : public UnknownDynamics {
 public:
  // `source` (the model file's path) is kept for Describe(). Throws std::invalid_argument for an input name
  // other than z1, z2, z3, t, or an invalid model.
  ModelPlant(FlsModel model, std::string source);

  double F(const double* z, double t, const double* u) const override;
  double D(double, const double*) const override { return 0.0; }
  std::unique_ptr<UnknownDynamics> Clone() const override;
  nlohmann::json Describe() const override;
  double ExtrapolationFraction() const override;
  void ResetStatistics() const override { calls_ = clamped_ = 0; }
  void CountEvaluations(long calls, long outside) const override {
    calls_ += calls;
    clamped_ += outside;
  }

  const FlsModel& model() const { return *model_; }

 private:
  ModelPlant(const ModelPlant& other);
  std::shared_ptr<const FlsModel> model_;
  std::string source_;
  std::vector<int> input_index_;             // per model input: 0..2 = z1..z3, 3 = t
  std::vector<double> lo_, hi_;              // per model input: the centre range
  std::shared_ptr<const FlsLayout> layout_;
  std::shared_ptr<const FlsFlatParameters> flat_;
  mutable std::unique_ptr<FlsWorkspace<double>> ws_;
  mutable std::vector<double> x_;
  mutable long calls_ = 0, clamped_ = 0;
};

}  // namespace t3tune
