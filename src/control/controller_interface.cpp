#include "t3tune/control/controller_interface.hpp"

namespace t3tune {

FuzzySmcController::FuzzySmcController(ControllerConfig config)
    : config_(std::move(config)), state_(config_), workspace_(config_) {}

}  // namespace t3tune
