// Private pieces shared by the C generators: literals in the chosen precision, tables, the common preamble and
// the FLS part (tables + the template of fls_c_template.hpp), so the FLS-only code and the controller code carry
// exactly the same evaluator.
#pragma once

#include <string>
#include <vector>

#include "t3tune/deploy/c_code.hpp"
#include "t3tune/fuzzy/fls_layout.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {
namespace deploy_internal {

class CEmitter {
 public:
  explicit CEmitter(const CCodeOptions& options);  // throws std::invalid_argument when options are invalid

  const std::string& name() const { return name_; }
  // A floating literal that reads back exactly: double "0.1", "5.0", "1e-12"; float "0.1f". Throws
  // std::invalid_argument for a non-finite value or one that overflows a float.
  std::string Real(double v) const;
  // "{a, b, c}" broken into lines of `per_line` entries.
  std::string RealList(const std::vector<double>& v, int per_line = 4) const;
  static std::string IntList(const std::vector<int>& v);
  // Replaces every "@P@" by the name.
  std::string Expand(const std::string& text) const;

  // The opening comment of both files.
  std::string Banner(const std::string& what) const;
  // Header part: the real typedef (guarded so several generated headers can be included together).
  std::string RealTypedef() const;
  // Implementation part: includes, math macros.
  std::string ImplementationPreamble() const;

 private:
  std::string name_;
  CCodeOptions options_;
};

// The FLS part of a header: size macros and the prototype of NAME_fls.
std::string FlsHeaderPart(const CEmitter& e, const FlsLayout& layout);
// The FLS part of an implementation: its tables and functions (NAME_fls is defined, everything else static).
std::string FlsImplementationPart(const CEmitter& e, const FlsModel& model, const FlsLayout& layout);

}  // namespace deploy_internal
}  // namespace t3tune
