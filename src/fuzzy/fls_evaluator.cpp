#include "t3tune/fuzzy/fls_evaluator.hpp"

namespace t3tune {

FlsFlatParameters::FlsFlatParameters(const FlsModel& model) {
  for (const FlsInput& in : model.inputs) {
    centres.insert(centres.end(), in.centres.begin(), in.centres.end());
    upper_widths.insert(upper_widths.end(), in.upper_widths.begin(), in.upper_widths.end());
    lower_widths.insert(lower_widths.end(), in.lower_widths.begin(), in.lower_widths.end());
  }
  upper_rules = model.upper_rules;
  lower_rules = model.lower_rules;
}

FlsEvaluator::FlsEvaluator(const FlsModel& model) : layout_(model), params_(model), workspace_(layout_) {}

}  // namespace t3tune
