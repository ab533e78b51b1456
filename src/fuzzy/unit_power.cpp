#include "t3tune/fuzzy/unit_power.hpp"

#include <algorithm>
#include <cmath>

namespace t3tune {
namespace {

// Two exponents count as equal when they differ by a few ulp: 0.2 + 0.5 is not bit-equal to 0.7, and the
// power changes by a relative p * |log d| * 1e-16, far below the products' own rounding.
bool SameExponent(double p, double q) { return std::fabs(p - q) <= 4e-16 * std::fmax(std::fabs(p), 1.0); }

// Products up to d^8 stay within a few ulp of pow(); larger integers take the exp route.
constexpr int kMaxExactInteger = 8;

// p = n + f with n <= 8 an integer and f a multiple of 1/4: reachable without a log.
bool IsQuarterExponent(double p) {
  const double n = std::floor(p);
  const double f = p - n;
  return p > 0.0 && n <= kMaxExactInteger && (f == 0.0 || f == 0.25 || f == 0.5 || f == 0.75);
}

}  // namespace

UnitPowerPlan::UnitPowerPlan(const std::vector<double>& exponents) {
  for (double p : exponents) use_log_ = use_log_ || !IsQuarterExponent(p);
  nodes_.push_back({Op::Kind::kProduct, 0, 0, 1.0});  // node 0: d itself (row 0)
  // Ascending order lets larger exponents reuse smaller ones (0.4 = 0.2 + 0.2).
  std::vector<double> sorted = exponents;
  std::sort(sorted.begin(), sorted.end());
  for (double p : sorted) Build(p);
  // Rows (see Op): node 0 is d itself (row 0), exp nodes take rows 2 .. 1 + NumExp (one Exp batch), the
  // others follow in build order, which is dependency order.
  for (size_t k = 1; k < nodes_.size(); ++k) num_exp_ += nodes_[k].kind == Op::Kind::kExp;
  std::vector<int> row(nodes_.size(), 0);
  int next_exp = 2, next_other = 2 + num_exp_;
  for (size_t k = 1; k < nodes_.size(); ++k) row[k] = nodes_[k].kind == Op::Kind::kExp ? next_exp++ : next_other++;
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t k = 1; k < nodes_.size(); ++k) {
      const Node& n = nodes_[k];
      if ((n.kind == Op::Kind::kExp) != (pass == 0)) continue;
      ops_.push_back({n.kind, row[k], row[static_cast<size_t>(n.a)], row[static_cast<size_t>(n.b)], n.exponent});
    }
  }
  for (double p : exponents) output_row_.push_back(row[static_cast<size_t>(Find(p))]);
  const int num_other = static_cast<int>(ops_.size()) - num_exp_;
  int index = 0;
  for (const unit_power_program::Entry& program : unit_power_program::kPrograms) {
    bool match = program.size == num_other;
    for (int k = 0; match && k < num_other; ++k) {
      const Op& a = ops_[static_cast<size_t>(num_exp_ + k)];
      const Op& b = program.ops[k];
      match = a.kind == b.kind && a.dest == b.dest && a.a == b.a && a.b == b.b;
    }
    if (match) program_ = index;
    ++index;
  }
  for (int k = 0; k < num_exp_; ++k) {
    series_.emplace_back(ops_[static_cast<size_t>(k)].exponent);
    series_usable_ = series_usable_ && ops_[static_cast<size_t>(k)].exponent <= UnitPowSeries::kMaxExponent;
  }
}

UnitPowSeries::UnitPowSeries(double exponent) : p(exponent) {
  // m^p = (m c_i)^p * c_i^(-p) holds for the double c_i itself, so the table uses it, not the midpoint.
  for (int i = 0; i < kTable; ++i) scale[i] = std::pow(Reciprocal(i), -p);
  long double c = 1.0L;  // C(p, k) = C(p, k - 1) (p - k + 1) / k, in extended precision
  coef[0] = 1.0;
  for (int k = 1; k <= kDegree; ++k) {
    c = c * (static_cast<long double>(p) - (k - 1)) / k;
    coef[k] = static_cast<double>(c);
  }
}

int UnitPowerPlan::Find(double p) const {
  for (size_t k = 0; k < nodes_.size(); ++k) {
    if (SameExponent(nodes_[k].exponent, p)) return static_cast<int>(k);
  }
  return -1;
}

int UnitPowerPlan::Add(Node node) {
  nodes_.push_back(node);
  return static_cast<int>(nodes_.size()) - 1;
}

int UnitPowerPlan::Build(double p) {
  if (int k = Find(p); k >= 0) return k;
  const double n = std::floor(p);
  const double f = p - n;
  if (f == 0.0 && n >= 2.0 && n <= kMaxExactInteger) {  // d^n = d^(n/2) * d^(n - n/2)
    const int ni = static_cast<int>(n);
    const int a = Build(static_cast<double>(ni / 2));
    const int b = Build(static_cast<double>(ni - ni / 2));
    return Add({Op::Kind::kProduct, a, b, p});
  }
  // The sum of two powers at hand costs one product.
  for (size_t a = 0; a < nodes_.size(); ++a) {
    const int b = Find(p - nodes_[a].exponent);
    if (b >= 0) return Add({Op::Kind::kProduct, static_cast<int>(a), b, p});
  }
  if (IsQuarterExponent(p) && n >= 1.0) {  // n + f = d^n * d^f
    const int a = Build(n);
    const int b = Build(f);
    return Add({Op::Kind::kProduct, a, b, p});
  }
  // Square roots for 1/2 and 1/4 even when the plan has a log: a sqrt is correctly rounded and cheaper than an
  // exp, and it runs beside the log instead of after it.
  if ((f == 0.5 || f == 0.25) && (n == 0.0 || !use_log_)) {
    const int a = Build(2.0 * p);
    return Add({Op::Kind::kSqrt, a, 0, p});
  }
  if (!use_log_ && f == 0.75) {
    const int a = Build(0.5);
    const int b = Build(0.25);
    return Add({Op::Kind::kProduct, a, b, p});
  }
  return Add({Op::Kind::kExp, 0, 0, p});
}

}  // namespace t3tune
