// Private to src/fuzzy: the active backend as an index into the variant tables of fls_evaluator.cpp and
// batch_math.cpp (the order of EvaluatorBackendNames()).
#pragma once

namespace t3tune {
namespace fuzzy_internal {

enum BackendIndex { kPortableBackend = 0, kAvx2Backend = 1, kAvx512Backend = 2, kNumBackends = 3 };

// The active backend; the first call reads the environment (see evaluator_backend.hpp).
BackendIndex ActiveBackend();

}  // namespace fuzzy_internal
}  // namespace t3tune
