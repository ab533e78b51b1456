#include "t3tune/ident/fls_parameter_vector.hpp"

#include <algorithm>
#include <stdexcept>

namespace t3tune {

FlsParameterVector::FlsParameterVector(const FlsModel& structure) : structure_(structure), layout_(structure) {
  std::string why;
  if (!structure.IsValid(&why)) throw std::invalid_argument("FlsParameterVector: " + why);
}

void FlsParameterVector::FromModel(const FlsModel& model, double* shape, double* consequents) const {
  if (model.type != type() || model.NumMfsTotal() != NumMfs() || model.NumRules() != NumRules() ||
      model.NumConsequentTerms() != RuleTerms()) {
    throw std::invalid_argument("FlsParameterVector::FromModel: model structure differs");
  }
  int j = 0;
  for (const FlsInput& in : model.inputs) {
    for (int k = 0; k < in.NumMfs(); ++k, ++j) {
      shape[CentreIndex(j)] = in.centres[static_cast<size_t>(k)];
      shape[LogWidthIndex(j)] = std::log(in.upper_widths[static_cast<size_t>(k)]);
      if (!Tied()) {
        const double ratio = std::clamp(in.lower_widths[static_cast<size_t>(k)] / in.upper_widths[static_cast<size_t>(k)],
                                        1e-9, 1.0 - 1e-9);
        shape[RatioIndex(j)] = std::log(ratio / (1.0 - ratio));
      }
    }
  }
  std::copy(model.upper_rules.begin(), model.upper_rules.end(), consequents);
  if (!Tied()) std::copy(model.lower_rules.begin(), model.lower_rules.end(), consequents + ConsequentsPerSide());
}

FlsModel FlsParameterVector::ToModel(const double* shape, const double* consequents) const {
  FlsArrays<double> a(*this);
  Map(shape, consequents, &a);
  const FlsParameters<double> p = a.View();
  FlsModel m = structure_;
  int j = 0;
  for (FlsInput& in : m.inputs) {
    for (int k = 0; k < in.NumMfs(); ++k, ++j) {
      in.centres[static_cast<size_t>(k)] = p.centres[j];
      in.upper_widths[static_cast<size_t>(k)] = p.upper_widths[j];
      // Keep 0 < wl <= wu exact after rounding (wu * sigmoid(r) cannot exceed wu, but guard denormals).
      in.lower_widths[static_cast<size_t>(k)] = std::max(std::min(p.lower_widths[j], p.upper_widths[j]), 1e-300);
    }
  }
  m.upper_rules.assign(p.upper_rules, p.upper_rules + ConsequentsPerSide());
  m.lower_rules.assign(p.lower_rules, p.lower_rules + ConsequentsPerSide());
  return m;
}

}  // namespace t3tune
