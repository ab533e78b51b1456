// The controller as the simulator sees it: reset before a run, one Step per control period, cloned per thread.
// Step receives only what a real robot gives (ControllerInput: time, measured z, the reference sample) and
// returns the inputs to hold over the next period (ControllerOutput::u; the other fields are diagnostics an
// implementation may leave at 0, except fhat, the estimate of Delta + d if it has one).
//
//   FuzzySmcController c(MakeControllerConfig(ControllerPreset::kDefault));   // the project's controller
//   RolloutResult r = Simulate(&c, scenario, &loop_workspace);               // sim/rollout.hpp
//
// A library user plugs in their own by deriving from Controller (examples/custom_parts_example.cpp).
#pragma once

#include <memory>

#include "t3tune/control/controller.hpp"

namespace t3tune {

class Controller {
 public:
  virtual ~Controller() = default;
  virtual void Reset() = 0;
  virtual ControllerOutput Step(const ControllerInput& in) = 0;
  virtual std::unique_ptr<Controller> Clone() const = 0;
};

// The optimal + sliding-mode controller with its fuzzy estimator (control/controller.hpp) behind the
// interface; owns its config, state and workspace.
class FuzzySmcController final : public Controller {
 public:
  explicit FuzzySmcController(ControllerConfig config);
  void Reset() override { state_.Reset(config_); }
  ControllerOutput Step(const ControllerInput& in) override {
    return t3tune::Step(config_, in, &state_, &workspace_);
  }
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<FuzzySmcController>(config_); }
  const ControllerConfig& config() const { return config_; }

 private:
  ControllerConfig config_;
  ControllerState state_;
  ControllerWorkspace workspace_;
};

}  // namespace t3tune
