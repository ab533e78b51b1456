#include "t3tune/fuzzy/fls_model.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace t3tune {

int FlsModel::NumRules() const {
  if (inputs.empty()) return 0;
  int m = 1;
  for (const FlsInput& in : inputs) m *= in.NumMfs();
  return m;
}

int FlsModel::NumMfsTotal() const {
  int s = 0;
  for (const FlsInput& in : inputs) s += in.NumMfs();
  return s;
}

namespace {

bool Fail(std::string* why, const std::string& message) {
  if (why != nullptr) *why = message;
  return false;
}

// Shortest text that reads back to v (0.7, not 0.69999999999999996).
std::string Num(double v) {
  std::string text;
  for (int digits = 15; digits <= 17; ++digits) {
    std::ostringstream os;
    os.precision(digits);
    os << v;
    text = os.str();
    if (std::strtod(text.c_str(), nullptr) == v) break;
  }
  return text;
}

}  // namespace

bool FlsModel::IsValid(std::string* why) const {
  if (inputs.empty()) return Fail(why, "inputs: must list at least one input");
  long long rules = 1;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const FlsInput& in = inputs[i];
    const std::string key = "inputs[" + std::to_string(i) + "]";
    if (in.name.empty()) return Fail(why, key + ".name: must not be empty");
    for (size_t k = 0; k < i; ++k) {
      if (inputs[k].name == in.name) return Fail(why, key + ".name: duplicate input name '" + in.name + "'");
    }
    if (in.centres.empty()) return Fail(why, key + ".centres: must have at least one MF");
    if (in.upper_widths.size() != in.centres.size()) {
      return Fail(why, key + ".upper_widths: expected " + std::to_string(in.centres.size()) + " entries, got " +
                           std::to_string(in.upper_widths.size()));
    }
    if (in.lower_widths.size() != in.centres.size()) {
      return Fail(why, key + ".lower_widths: expected " + std::to_string(in.centres.size()) + " entries, got " +
                           std::to_string(in.lower_widths.size()));
    }
    for (size_t j = 0; j < in.centres.size(); ++j) {
      const std::string idx = "[" + std::to_string(j) + "]";
      if (!std::isfinite(in.centres[j])) return Fail(why, key + ".centres" + idx + ": not a finite number");
      if (!std::isfinite(in.upper_widths[j])) return Fail(why, key + ".upper_widths" + idx + ": not a finite number");
      if (!std::isfinite(in.lower_widths[j])) return Fail(why, key + ".lower_widths" + idx + ": not a finite number");
      if (!(in.lower_widths[j] > 0.0)) {
        return Fail(why, key + ".lower_widths" + idx + " = " + Num(in.lower_widths[j]) + ": must be > 0");
      }
      if (!(in.lower_widths[j] <= in.upper_widths[j])) {
        return Fail(why, key + ".lower_widths" + idx + " = " + Num(in.lower_widths[j]) + " > upper_widths" + idx +
                             " = " + Num(in.upper_widths[j]) + ": must have 0 < wl <= wu");
      }
      if (type == FlsType::kT1 && in.lower_widths[j] != in.upper_widths[j]) {
        return Fail(why, key + ".lower_widths" + idx + ": a t1 model needs lower_widths == upper_widths");
      }
    }
    rules *= static_cast<long long>(in.centres.size());
    if (rules > 1000000) return Fail(why, "inputs: more than 1000000 rules");
  }
  if (slices.empty()) return Fail(why, "slices: must list at least one [al, au] pair");
  for (size_t k = 0; k < slices.size(); ++k) {
    const std::string key = "slices[" + std::to_string(k) + "]";
    const double al = slices[k].lower_level, au = slices[k].upper_level;
    if (!std::isfinite(al) || !(al > 0.0) || !(al <= 1.0)) {
      return Fail(why, key + "[0] = " + Num(al) + ": level must be in (0, 1]");
    }
    if (!std::isfinite(au) || !(au > 0.0) || !(au <= 1.0)) {
      return Fail(why, key + "[1] = " + Num(au) + ": level must be in (0, 1]");
    }
    if (!(al <= au)) return Fail(why, key + ": needs al <= au, got al = " + Num(al) + ", au = " + Num(au));
  }
  if (type != FlsType::kT3) {
    if (slices.size() != 1 || slices[0].lower_level != 1.0 || slices[0].upper_level != 1.0) {
      return Fail(why, std::string("slices: a ") + FlsTypeToString(type) + " model has exactly one slice [1, 1]");
    }
  }
  const size_t m = static_cast<size_t>(rules) * static_cast<size_t>(NumConsequentTerms());
  const std::string what = consequent_order == ConsequentOrder::kConstant
                               ? " entries (the rule grid), got "
                               : " entries (the rule grid times " + std::to_string(NumConsequentTerms()) +
                                     " first-order terms), got ";
  if (upper_rules.size() != m) {
    return Fail(why, "rules.upper: expected " + std::to_string(m) + what + std::to_string(upper_rules.size()));
  }
  if (lower_rules.size() != m) {
    return Fail(why, "rules.lower: expected " + std::to_string(m) + what + std::to_string(lower_rules.size()));
  }
  for (size_t l = 0; l < m; ++l) {
    const std::string idx = "[" + std::to_string(l) + "]";
    if (!std::isfinite(upper_rules[l])) return Fail(why, "rules.upper" + idx + ": not a finite number");
    if (!std::isfinite(lower_rules[l])) return Fail(why, "rules.lower" + idx + ": not a finite number");
    if (type == FlsType::kT1 && upper_rules[l] != lower_rules[l]) {
      return Fail(why, "rules.lower" + idx + ": a t1 model needs lower == upper");
    }
  }
  return true;
}

std::vector<FlsSlice> FlsModel::DefaultSlices(FlsType type) {
  if (type == FlsType::kT3) return {{0.2, 0.4}, {0.5, 0.7}, {0.8, 1.0}};
  return {{1.0, 1.0}};
}

FlsModel FlsModel::WithFirstOrderConsequents() const {
  if (consequent_order == ConsequentOrder::kFirstOrder) return *this;
  FlsModel m = *this;
  m.consequent_order = ConsequentOrder::kFirstOrder;
  const size_t terms = static_cast<size_t>(m.NumConsequentTerms());
  auto widen = [terms](const std::vector<double>& w) {
    std::vector<double> out(w.size() * terms, 0.0);
    for (size_t l = 0; l < w.size(); ++l) out[l * terms] = w[l];
    return out;
  };
  m.upper_rules = widen(upper_rules);
  m.lower_rules = widen(lower_rules);
  return m;
}

FlsModel FlsModel::MakeGrid(FlsType type, const std::vector<std::string>& names,
                            const std::vector<std::array<double, 2>>& ranges, const std::vector<int>& mfs,
                            double upper_factor, double lower_factor) {
  FlsModel m;
  m.type = type;
  m.slices = DefaultSlices(type);
  for (size_t i = 0; i < names.size(); ++i) {
    FlsInput in;
    in.name = names[i];
    const int n = mfs[i];
    const double lo = ranges[i][0], hi = ranges[i][1];
    const double spacing = n > 1 ? (hi - lo) / (n - 1) : std::max(hi - lo, 1.0);
    for (int j = 0; j < n; ++j) {
      in.centres.push_back(n > 1 ? lo + j * spacing : 0.5 * (lo + hi));
      in.upper_widths.push_back(upper_factor * spacing);
      in.lower_widths.push_back((type == FlsType::kT1 ? upper_factor : lower_factor) * spacing);
    }
    m.inputs.push_back(in);
  }
  m.upper_rules.assign(static_cast<size_t>(m.NumRules()), 0.0);
  m.lower_rules.assign(static_cast<size_t>(m.NumRules()), 0.0);
  return m;
}

}  // namespace t3tune
