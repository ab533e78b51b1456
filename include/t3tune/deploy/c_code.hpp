// Generated C code for deployment (docs/deploy.md): what the generators in fls_c_generator.hpp and
// controller_c_generator.hpp return, and how it is written to disk.
//
//   CCodeOptions options;
//   options.name = "robot_ctrl";                 // prefix of every public symbol and the file names
//   options.precision = CPrecision::kFloat;      // typedef float robot_ctrl_real; float literals and libm calls
//   CCode code = GenerateControllerC(config, options);
//   WriteCCode("out", code, /*header_only=*/false);   // out/robot_ctrl.h, out/robot_ctrl.c (atomic)
//
// The code is C99 with the values baked in as literals (shortest text that reads back to the same double or
// float), no heap, no I/O, no globals that change, and nothing but <math.h> and <stddef.h>; it compiles
// warning-free with -std=c99 -pedantic -Wall -Wextra -Werror and as C++ (the header has extern "C" guards).
// Header-only form: one NAME.h whose implementation is compiled where NAME_IMPLEMENTATION is defined before
// the #include (in exactly one translation unit).
#pragma once

#include <string>
#include <vector>

#include "t3tune/core/enum_names.hpp"

namespace t3tune {

enum class CPrecision { kDouble, kFloat };
inline constexpr EnumName<CPrecision> kCPrecisionNames[] = {
    {CPrecision::kDouble, "double"}, {CPrecision::kFloat, "float"}};
T3TUNE_ENUM_FUNCTIONS(CPrecision, kCPrecisionNames)

// [A-Za-z_][A-Za-z0-9_]*, not starting with "__", at most 40 characters (the symbols add suffixes).
bool IsCIdentifier(const std::string& s);

struct CCodeOptions {
  std::string name = "t3tune_controller";
  CPrecision precision = CPrecision::kDouble;
  std::string provenance;  // lines for the header comment (e.g. the parameter file and its provenance)

  // "CCodeOptions::name = '1x': must be a C identifier ..."
  bool IsValid(std::string* why) const;
};

struct CCode {
  std::string name;            // CCodeOptions::name
  std::string header;          // NAME.h: types, sizes, prototypes
  std::string implementation;  // the body of NAME.c after its #include "NAME.h"
  bool has_controller = false; // NAME_init / NAME_step present (GenerateControllerC), else only NAME_fls

  std::string HeaderFileName() const { return name + ".h"; }
  std::string SourceFileName() const { return name + ".c"; }
  std::string Source() const;      // NAME.c
  std::string HeaderOnly() const;  // NAME.h with the implementation behind #ifdef NAME_IMPLEMENTATION
};

// Writes DIR/NAME.h and DIR/NAME.c, or only the header-only DIR/NAME.h; returns the paths written.
// Throws InputError when DIR cannot be written.
std::vector<std::string> WriteCCode(const std::string& dir, const CCode& code, bool header_only);

}  // namespace t3tune
