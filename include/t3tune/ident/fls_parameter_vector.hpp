// Unconstrained least-squares parameters of an FLS (identification), and their map to the evaluator's
// flat arrays. Two Ceres parameter blocks:
//
//   shape       = [ c (nmf) | s (nmf) | r (nmf, T2/T3 only) ]   nmf = total number of MFs
//   consequents = [ wbar (M t) | wlow (M t, T2/T3 only) ]       M = number of rules, t = terms per rule
//
// (t = 1 for constant consequents; t = n + 1 for first-order ones, rule l's c0, c_1 .. c_n at l t.)
//
// with wu = exp(s) and wl = wu * sigmoid(r), so every real vector gives a valid model (0 < wl < wu);
// T1 ties wl = wu and wlow = wbar by having no r and no wlow. Centres are free (the evaluator clamps inputs
// to [min c, max c]). Slice levels are structure, not parameters.
//
//   FlsParameterVector pv(model);                       // structure: type, inputs, MF counts, slices
//   std::vector<double> shape(pv.ShapeSize()), cons(pv.ConsequentSize());
//   pv.FromModel(model, shape.data(), cons.data());     // inverse map (wl == wu is clipped to 1 - 1e-9)
//   FlsArrays<double> a(pv);  pv.Map(shape.data(), cons.data(), &a);
//   double y = EvaluateFls(pv.layout(), a.View(), x, &ws);
//   FlsModel fitted = pv.ToModel(shape.data(), cons.data());
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_layout.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {

class FlsParameterVector;

// Evaluator arrays computed from raw parameters (centres and widths owned, rules borrowed).
template <typename T>
struct FlsArrays {
  std::vector<T> centres, upper_widths, lower_widths;
  const T* upper_rules = nullptr;
  const T* lower_rules = nullptr;
  bool tied_widths = false;  // T1: lower widths are the upper ones
  explicit FlsArrays(const FlsParameterVector& pv);
  FlsParameters<T> View() const {
    return {centres.data(), upper_widths.data(), tied_widths ? upper_widths.data() : lower_widths.data(),
            upper_rules, lower_rules};
  }
};

class FlsParameterVector {
 public:
  explicit FlsParameterVector(const FlsModel& structure);

  const FlsLayout& layout() const { return layout_; }
  const FlsModel& structure() const { return structure_; }
  FlsType type() const { return structure_.type; }
  bool Tied() const { return structure_.type == FlsType::kT1; }
  int NumMfs() const { return layout_.NumMfsTotal(); }
  int NumRules() const { return layout_.num_rules; }
  int ShapeSize() const { return (Tied() ? 2 : 3) * NumMfs(); }
  int RuleTerms() const { return layout_.consequent_terms; }
  int ConsequentsPerSide() const { return layout_.NumRuleParameters(); }  // M t
  int ConsequentSize() const { return (Tied() ? 1 : 2) * ConsequentsPerSide(); }
  int NumParameters() const { return ShapeSize() + ConsequentSize(); }
  // Positions in the shape block of MF `mf`'s centre, log upper width and width-ratio logit.
  int CentreIndex(int mf) const { return mf; }
  int LogWidthIndex(int mf) const { return NumMfs() + mf; }
  int RatioIndex(int mf) const { return 2 * NumMfs() + mf; }  // T2/T3 only
  // Position in the consequent block of term t of rule l's upper / lower consequent (T1: tied, the upper one).
  int UpperTermIndex(int rule, int term) const { return rule * RuleTerms() + term; }
  int LowerTermIndex(int rule, int term) const {
    return (Tied() ? 0 : ConsequentsPerSide()) + UpperTermIndex(rule, term);
  }

  void FromModel(const FlsModel& model, double* shape, double* consequents) const;
  FlsModel ToModel(const double* shape, const double* consequents) const;

  template <typename T>
  void Map(const T* shape, const T* consequents, FlsArrays<T>* out) const {
    using std::exp;
    const int nmf = NumMfs();
    for (int j = 0; j < nmf; ++j) {
      out->centres[j] = shape[CentreIndex(j)];
      out->upper_widths[j] = exp(shape[LogWidthIndex(j)]);
      if (!Tied()) out->lower_widths[j] = out->upper_widths[j] / (T(1.0) + exp(-shape[RatioIndex(j)]));
    }
    out->upper_rules = consequents;
    out->lower_rules = consequents + (Tied() ? 0 : ConsequentsPerSide());
  }

 private:
  FlsModel structure_;  // names, slices, MF counts (its numbers are not used)
  FlsLayout layout_;
};

template <typename T>
FlsArrays<T>::FlsArrays(const FlsParameterVector& pv)
    : centres(static_cast<size_t>(pv.NumMfs())),
      upper_widths(static_cast<size_t>(pv.NumMfs())),
      lower_widths(pv.Tied() ? 0 : static_cast<size_t>(pv.NumMfs())),
      tied_widths(pv.Tied()) {}

}  // namespace t3tune
