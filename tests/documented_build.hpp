// Which build reproduces the documented closed-loop numbers to their printed digits.
//
// They are the bits of the build that produced them: Release (-O3). Every evaluator backend gives the same bits
// (include/t3tune/fuzzy/evaluator_backend.hpp: the evaluator fuses only explicit multiply-adds), so any
// backend reproduces them. The Debug-type builds (-Og: presets debug and sanitize) are not shown to: their
// last bits differed before the evaluator was made contraction-free, and that has not been re-checked.
// A closed loop with a switching control amplifies the last bits to the 4th printed digit and flips runs at
// the edge of divergence. Tests assert the printed digits only in the documented build, and in every build
// what holds whatever the last bits (the documented 95 % intervals, outcomes away from the divergence bound).
#pragma once

#include <string>

namespace t3tune::testing {

// "" in the documented build, else why this one is not it.
inline std::string WhyNotTheDocumentedBuild() {
#ifndef T3TUNE_DOCUMENTED_NUMBERS_BUILD
  return "not a Release build: the documented numbers are those of a Release build";
#else
  return "";
#endif
}

// True in the builds that are not the documented one (sanitizer, Debug-type): heavy tests scale their budgets
// down there.
inline bool InstrumentedBuild() { return !WhyNotTheDocumentedBuild().empty(); }

}  // namespace t3tune::testing
