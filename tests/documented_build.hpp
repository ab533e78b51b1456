// Which build reproduces the documented closed-loop numbers to their printed digits.
//
// They are the bits of the build that produced them: Release (-O3) with the avx512 evaluator backend (the
// development and CI machines have AVX-512). Another build rounds differently: GCC contracts a * b + c into an
// FMA only from -O2 on (its widening-multiply pass), so the Debug-type builds' -Og (presets debug and
// sanitize, the latter run by CI) give other last bits, and the backends round log / exp / pow differently
// (include/t3tune/fuzzy/evaluator_backend.hpp).
// A closed loop with a switching control amplifies the last bits to the 4th printed digit and flips runs at
// the edge of divergence. Tests assert the printed digits only in the documented build, and in every build
// what holds whatever the last bits (the documented 95 % intervals, outcomes away from the divergence bound).
#pragma once

#include <string>

#include "t3tune/fuzzy/evaluator_backend.hpp"

namespace t3tune::testing {

// "" in the documented build, else why this one is not it.
inline std::string WhyNotTheDocumentedBuild() {
#ifndef T3TUNE_DOCUMENTED_NUMBERS_BUILD
  return "not a Release build: the documented numbers' last bits come from -O3 (FMA contraction)";
#else
  const std::string backend = ActiveEvaluatorBackend();
  if (backend != "avx512") return "evaluator backend " + backend + ": the documented numbers come from avx512";
  return "";
#endif
}

}  // namespace t3tune::testing
