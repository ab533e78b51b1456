// Which builds reproduce the documented numbers to their printed digits, and which run a reduced workload.
//
// The documented numbers are the bits of a Release (-O3) build. Every evaluator backend gives the same bits
// (include/t3tune/fuzzy/evaluator_backend.hpp: the evaluator fuses only explicit multiply-adds), and the
// build types do too: without -march the compiler has no fused multiply-add to contract into, and nothing is
// built with -ffast-math, so -O2 / -O3 / -Og round the same operations in the same order. The sanitizer build
// (preset `sanitize`: Debug build type at -O2, ASan + UBSan) is checked to give the same bits by the suite
// itself: it asserts the documented numbers too. A closed loop with a switching control amplifies any
// difference in the last bits to the 4th printed digit, so a build that rounded differently would fail here.
//
// The sanitizer build runs about 7x slower (docs/reliability.md); its heaviest tests (over ~30 s in Release) run a reduced workload
// (fewer seeds or plants, ReducedWorkload()): the same code paths, with the assertions that need the full
// workload (the aggregate over every seed, the documented table) kept for the full runs.
#pragma once

#include <cstdlib>
#include <string>

namespace t3tune::testing {

// "" in a build that reproduces the documented numbers, else why this one does not.
inline std::string WhyNotTheDocumentedBuild() {
#ifndef T3TUNE_DOCUMENTED_NUMBERS_BUILD
  return "not a Release or sanitizer build: the documented numbers are those of a Release build";
#else
  return "";
#endif
}

// Whether the heaviest tests run their reduced workload: T3TUNE_TEST_WORKLOAD=reduced or =full decides in any
// build (so the reduced workload can be run and timed in Release); unset, the sanitizer build
// (T3TUNE_INSTRUMENTED_BUILD) runs the reduced one and every other build the full one.
inline bool ReducedWorkload() {
  const char* set = std::getenv("T3TUNE_TEST_WORKLOAD");
  const std::string workload = set != nullptr ? set : "";
  if (workload == "reduced") return true;
  if (workload == "full") return false;
#ifdef T3TUNE_INSTRUMENTED_BUILD
  return true;
#else
  return false;
#endif
}

}  // namespace t3tune::testing
