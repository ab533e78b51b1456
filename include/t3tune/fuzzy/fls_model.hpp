// A type-1, interval type-2 or type-3 fuzzy logic system (FLS) with triangular-based MFs on a full rule grid.
//
// This is the immutable description of docs/definitions.md#the-fuzzy-system: inputs with their MFs (centre `c`,
// upper half-width `wu`, lower half-width `wl`, 0 < wl <= wu, same unit as the input), K slices with levels
// (al <= au in (0, 1]), and two consequent vectors (upper `wbar`, lower `wlow`) of one entry per rule.
// Rules enumerate the grid with the LAST input varying fastest.
//
//   FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"e1", "e3"}, {{-2, 2}, {-2, 2}}, {5, 5});
//   std::string why;
//   if (!m.IsValid(&why)) throw std::invalid_argument(why);
//   FlsEvaluator eval(m);               // see fls_evaluator.hpp
//   double y = eval.Evaluate(x);
//
// T1 is stored as T2 with wl == wu and wlow == wbar (exactly a zero-order Takagi-Sugeno system).
//
// Consequents are constants (zero order, the default) or first order (Takagi-Sugeno): rule l's upper and lower
// consequents are then c0 + sum_j c_j x_j of the clamped inputs, stored as NumInputs() + 1 numbers per rule
// (c0 first). The output reading says how the slice outputs are averaged (docs/evaluator.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "t3tune/core/enum_names.hpp"

namespace t3tune {

enum class FlsType { kT1, kT2, kT3 };
inline constexpr EnumName<FlsType> kFlsTypeNames[] = {
    {FlsType::kT1, "t1"}, {FlsType::kT2, "t2"}, {FlsType::kT3, "t3"}};
T3TUNE_ENUM_FUNCTIONS(FlsType, kFlsTypeNames)

// The consequent of one rule: a constant, or linear in the (clamped) inputs.
enum class ConsequentOrder { kConstant, kFirstOrder };
inline constexpr EnumName<ConsequentOrder> kConsequentOrderNames[] = {{ConsequentOrder::kConstant, "constant"},
                                                                      {ConsequentOrder::kFirstOrder, "first-order"}};
T3TUNE_ENUM_FUNCTIONS(ConsequentOrder, kConsequentOrderNames)

// How the slice outputs Fu_k (at level au_k) and Fl_k (at level al_k) are averaged into y, the readings of
// paper (23): y = sum_k (gu_k Fu_k + gl_k Fl_k) / sum_k (gu_k + gl_k) with
//   own-level       gu = au,     gl = al      (the default)
//   inverse-level   gu = 1/au,   gl = 1/al    (the weights are the MF exponents m = 1/a)
//   cross-weighted  gu = al,     gl = au      (paper (23) as printed: the upper slice's output by the lower level)
// T1 and T2 (one slice (1, 1)) give the same y under every reading.
enum class OutputReading { kOwnLevel, kInverseLevel, kCrossWeighted };
inline constexpr EnumName<OutputReading> kOutputReadingNames[] = {{OutputReading::kOwnLevel, "own-level"},
                                                                  {OutputReading::kInverseLevel, "inverse-level"},
                                                                  {OutputReading::kCrossWeighted, "cross-weighted"}};
T3TUNE_ENUM_FUNCTIONS(OutputReading, kOutputReadingNames)

struct FlsInput {
  std::string name;
  std::vector<double> centres;       // strictly increasing is not required, but typical
  std::vector<double> upper_widths;  // wu > 0
  std::vector<double> lower_widths;  // 0 < wl <= wu
  int NumMfs() const { return static_cast<int>(centres.size()); }
};

struct FlsSlice {
  double lower_level = 1.0;  // al in (0, 1]
  double upper_level = 1.0;  // au in [al, 1]
};

struct FlsModel {
  FlsType type = FlsType::kT3;
  std::vector<FlsInput> inputs;
  std::vector<FlsSlice> slices;
  std::vector<double> upper_rules;  // wbar, NumConsequentTerms() per rule (rule l's at l * terms)
  std::vector<double> lower_rules;  // wlow, likewise
  ConsequentOrder consequent_order = ConsequentOrder::kConstant;
  OutputReading output_reading = OutputReading::kOwnLevel;

  int NumInputs() const { return static_cast<int>(inputs.size()); }
  int NumRules() const;        // prod_i N_i (0 without inputs)
  int NumMfsTotal() const;     // sum_i N_i
  // Numbers per rule consequent: 1 (constant), or NumInputs() + 1 (first order: c0, c_1 .. c_n).
  int NumConsequentTerms() const {
    return consequent_order == ConsequentOrder::kFirstOrder ? NumInputs() + 1 : 1;
  }
  int NumRuleParameters() const { return NumRules() * NumConsequentTerms(); }  // entries of upper_rules

  // Checks sizes, finiteness, 0 < wl <= wu, levels in (0, 1] with al <= au, and the T1 ties
  // (wl == wu, wlow == wbar, one slice (1, 1)). On failure writes a message naming the key
  // (e.g. "inputs[1].lower_widths[3] = 2 > upper_widths[3] = 1.5") to *why.
  bool IsValid(std::string* why) const;

  // Default slice levels of docs/definitions.md#the-fuzzy-system: T3 (0.2,0.4),(0.5,0.7),(0.8,1.0); T2 and T1 (1,1).
  static std::vector<FlsSlice> DefaultSlices(FlsType type);

  // This model with first-order consequents: each constant w becomes c0 = w with zero slopes (same y).
  FlsModel WithFirstOrderConsequents() const;

  // Evenly spaced centres over each [lo, hi], zero consequents, widths as multiples of the spacing:
  // wu = upper_factor * spacing, wl = lower_factor * spacing (T1 uses wl = wu).
  static FlsModel MakeGrid(FlsType type, const std::vector<std::string>& names,
                           const std::vector<std::array<double, 2>>& ranges, const std::vector<int>& mfs,
                           double upper_factor = 1.5, double lower_factor = 1.0);
};

}  // namespace t3tune
