// F and d given as formulas (muParser), e.g. F = "0.8*sin(z1) + 0.3*z2^2", d = "sin(0.1*_pi*t)".
// Variables: z1, z2, z3, t, u1, u2 (the inputs held over the control period); constants _pi, _e; muParser's
// functions (sin, cos, tanh, exp, sqrt, abs, min, max, ...) and operators (+ - * / ^, comparisons, ?:).
// Formulas are compiled once; an evaluation reads the variable slots and runs muParser's bytecode (no heap
// allocation). A syntax error or an unknown name throws FormulaError with the 0-based column.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "t3tune/dynamics/plant.hpp"

namespace mu {
class Parser;
}

namespace t3tune {

class FormulaError : public std::runtime_error {
 public:
  FormulaError(const std::string& what, int column) : std::runtime_error(what), column_(column) {}
  int column() const { return column_; }  // 0-based position in the formula, -1 when unknown

 private:
  int column_;
};

class ExpressionPlant final : public UnknownDynamics {
 public:
  // Throws FormulaError naming the formula ("F" or "d") and the column.
  ExpressionPlant(const std::string& f_formula, const std::string& d_formula);
  ~ExpressionPlant() override;

  double F(const double* z, double t, const double* u) const override;
  double D(double t, const double* z) const override;
  std::unique_ptr<UnknownDynamics> Clone() const override;
  nlohmann::json Describe() const override;

  const std::string& f_formula() const { return f_formula_; }
  const std::string& d_formula() const { return d_formula_; }

 private:
  struct Slots {
    double z1 = 0, z2 = 0, z3 = 0, t = 0, u1 = 0, u2 = 0;
  };
  std::string f_formula_, d_formula_;
  std::unique_ptr<Slots> slots_;  // stable addresses for muParser's variable bindings
  std::unique_ptr<mu::Parser> f_, d_;
};

}  // namespace t3tune
