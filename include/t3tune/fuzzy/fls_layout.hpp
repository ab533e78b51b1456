// The structure of an FLS without its numbers: MF counts, rule strides, the distinct slice levels.
// Shared by the evaluator (any scalar) and by code that packs parameters into flat arrays
// (identification, tuning, export). Built once from an FlsModel; cheap to copy.
#pragma once

#include <vector>

#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {

struct FlsLayout {
  FlsType type = FlsType::kT3;
  std::vector<int> mfs;          // N_i per input
  std::vector<int> mf_offset;    // offset of input i's MFs in a flat array (size n + 1)
  std::vector<int> rule_stride;  // rule index = sum_i j_i * rule_stride[i]; last input has stride 1
  int num_rules = 0;
  int consequent_terms = 1;  // numbers per rule consequent (FlsModel::NumConsequentTerms)
  // Distinct levels appearing in the slices, with y = sum_q level_weight[q] * N_q / D_q.
  std::vector<double> levels;
  // The slice weights (of the model's OutputReading) that fall on levels[q], divided by their total.
  std::vector<double> level_weight;
  // The powers the memberships need at those levels: du^(1/a_q) (upper) and dl^(a_q) (lower).
  UnitPowerPlan upper_powers, lower_powers;

  explicit FlsLayout(const FlsModel& model);
  FlsLayout() = default;
  int NumInputs() const { return static_cast<int>(mfs.size()); }
  int NumMfsTotal() const { return mf_offset.empty() ? 0 : mf_offset.back(); }
  int NumLevels() const { return static_cast<int>(levels.size()); }
  bool FirstOrder() const { return consequent_terms > 1; }
  int NumRuleParameters() const { return num_rules * consequent_terms; }  // entries of each rule array
  int MaxMfsPerInput() const;
};

}  // namespace t3tune
