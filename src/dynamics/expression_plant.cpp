#include "t3tune/dynamics/expression_plant.hpp"

#include <muParser.h>

#include <limits>

namespace t3tune {
namespace {

std::unique_ptr<mu::Parser> Compile(const std::string& name, const std::string& formula, double* z1, double* z2,
                                    double* z3, double* t, double* u1, double* u2) {
  auto p = std::make_unique<mu::Parser>();
  try {
    p->DefineVar("z1", z1);
    p->DefineVar("z2", z2);
    p->DefineVar("z3", z3);
    p->DefineVar("t", t);
    p->DefineVar("u1", u1);
    p->DefineVar("u2", u2);
    p->SetExpr(formula);
    p->Eval();  // parses now: syntax errors and unknown names surface here, not in the first rollout
  } catch (const mu::Parser::exception_type& e) {
    const int pos = e.GetPos();
    std::string what = name + " = '" + formula + "': " + e.GetMsg();
    if (pos >= 0) what += " (column " + std::to_string(pos + 1) + ")";
    throw FormulaError(what, pos);
  }
  return p;
}

}  // namespace

ExpressionPlant::ExpressionPlant(const std::string& f_formula, const std::string& d_formula)
    : f_formula_(f_formula), d_formula_(d_formula.empty() ? "0" : d_formula), slots_(std::make_unique<Slots>()) {
  Slots& s = *slots_;
  f_ = Compile("F", f_formula_, &s.z1, &s.z2, &s.z3, &s.t, &s.u1, &s.u2);
  d_ = Compile("d", d_formula_, &s.z1, &s.z2, &s.z3, &s.t, &s.u1, &s.u2);
}

ExpressionPlant::~ExpressionPlant() = default;

double ExpressionPlant::F(const double* z, double t, const double* u) const {
  Slots& s = *slots_;
  s.z1 = z[0];
  s.z2 = z[1];
  s.z3 = z[2];
  s.t = t;
  s.u1 = u[0];
  s.u2 = u[1];
  try {
    return f_->Eval();
  } catch (const mu::Parser::exception_type&) {
    return std::numeric_limits<double>::quiet_NaN();  // a run-time fault is a divergence, not an exception
  }
}

double ExpressionPlant::D(double t, const double* z) const {
  Slots& s = *slots_;
  s.z1 = z[0];
  s.z2 = z[1];
  s.z3 = z[2];
  s.t = t;
  try {
    return d_->Eval();
  } catch (const mu::Parser::exception_type&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

std::unique_ptr<UnknownDynamics> ExpressionPlant::Clone() const {
  return std::make_unique<ExpressionPlant>(f_formula_, d_formula_);
}

nlohmann::json ExpressionPlant::Describe() const {
  return {{"kind", "expression"}, {"F", f_formula_}, {"d", d_formula_}};
}

}  // namespace t3tune
