// Exact, hand-derived derivatives of an FLS output with respect to its MF shape parameters (the shape block
// of FlsParameterVector: centres c, log upper widths s, width-ratio logits r), for doubles. The same
// numbers as ceres::Jet through the parameterisation and EvaluateFls (tests/ident_shape_gradient_test.cpp
// checks both and central differences), about 5x cheaper per Jacobian row: no derivative lanes are carried
// through the evaluator, only the chain rule below.
//
//   FlsShapeGradient g(pv);
//   g.SetParameters(shape, consequents);        // once per parameter vector
//   std::vector<int> ids;
//   double y = g.Compute(x, row, &ids);         // row: ShapeSize() entries; row[id] set for id in ids
//
// The math (docs/definitions.md#the-fuzzy-system as evaluated by fls_evaluator.hpp): per level q, y = sum_q G_q N_q with
// G_q = weight_q / D_q, N_q = sum_l (U_lq wbar_l + L_lq wlow_l), D_q = prod_i SU_iq + prod_i SL_iq (SU_iq:
// the sum of input i's upper memberships). For the membership M of slot (i, j) on one side at level q,
//
//   dy/dM_ijq = G_q (P_ijq - (N_q / D_q) prod_{k != i} S_kq),   P_ijq = sum_{l: l_i = j} prod_{k != i} M_k,l_k,q w_l
//
// and M = 1 - d^p with d = |x_c - c| / w, dM/dd = -p d^(p - 1) (0 at d = 0, the definition's convention);
// dd/dc = -sign(x_c - c) / w, dd/ds = -d, and for the lower width dd/dr = -d (1 - sigmoid(r)). An input
// clamped to a centre c_m (x outside [min c, max c]) moves with c_m: dd_j/dc_m = sign(x_c - c_j) / w_j.
// Only MFs whose upper support contains the clamped input are touched (ids lists their c, s, r in input
// order, the same set the Jet path seeds). A NaN input returns NaN with no ids; an input with no active MF
// (zero denominator) returns 0 with zero derivatives.
// Not thread-safe (keeps scratch); one object per thread.
#pragma once

#include <string>
#include <vector>

#include "t3tune/core/enum_names.hpp"
#include "t3tune/ident/fls_parameter_vector.hpp"

namespace t3tune {

// How the equation-error costs compute their shape Jacobian: this class, or ceres::Jet through the
// evaluator (the consequent block is the exact regressor either way).
enum class ShapeDerivatives { kAnalytic, kJet };
inline constexpr EnumName<ShapeDerivatives> kShapeDerivativesNames[] = {
    {ShapeDerivatives::kAnalytic, "analytic"}, {ShapeDerivatives::kJet, "jet"}};
T3TUNE_ENUM_FUNCTIONS(ShapeDerivatives, kShapeDerivativesNames)

class FlsShapeGradient {
 public:
  explicit FlsShapeGradient(const FlsParameterVector& pv);
  // Raw parameters (borrowed until the next call): the shape and consequent blocks.
  void SetParameters(const double* shape, const double* consequents);
  // y(x); *ids = the touched shape ids; row[id] = dy/dshape[id] for those (other entries untouched).
  double Compute(const double* x, double* row, std::vector<int>* ids);

 private:
  // The active MFs of one footprint side: slots grouped by input (input i: first[i] .. first[i] + count[i]).
  struct Side {
    std::vector<int> first, count, mf, local;  // local: index of the MF within its input
    std::vector<double> d, sign;               // normalised distance (padded for UnitPowers), sign(x_c - c)
    std::vector<double> value, slope;          // [slot][level] membership and dM/dd
    std::vector<double> partial;               // [slot][level] P of the header
    std::vector<double> sum, others;           // [input][level] S and prod_{k != i} S_k
    std::vector<double> numerator, product;    // [level] N and prod_i S_i of this side
    int total = 0;
  };
  void Resize(Side* side) const;
  void Memberships(Side* side, const double* const* powers, const std::vector<double>& exponents);
  void Accumulate(Side* side, const double* rules);

  const FlsParameterVector& pv_;
  int n_, nr_;
  bool tied_;
  std::vector<double> upper_exponents_, lower_exponents_;  // 1 / a_q and a_q
  std::vector<double> centres_, upper_widths_, lower_widths_, ratio_slope_;  // ratio_slope: 1 - sigmoid(r)
  const double* upper_rules_ = nullptr;
  const double* lower_rules_ = nullptr;
  std::vector<int> clamp_;  // per input: the MF the input is clamped to, or -1
  Side upper_, lower_;
  std::vector<double> power_scratch_;
  std::vector<double> gain_, ratio_;  // [level] G_q = weight_q / D_q and N_q / D_q
  std::vector<const double*> upper_rows_, lower_rows_;
  std::vector<int> odometer_, slot_;  // Accumulate's combination of leading slots
  std::vector<double> prefix_, suffix_;
};

}  // namespace t3tune
