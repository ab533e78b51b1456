// Which compiled variant ("backend") of the double FLS evaluator runs: the kernel of fls_evaluator.hpp is
// compiled once per instruction set (src/fuzzy/fls_evaluator.cpp, batch_math.cpp), and one of them is active
// for the whole process.
//
//   portable  baseline x86-64 (SSE2); fused multiply-adds through the C library's fma(). Runs on every CPU.
//   avx2      x86-64-v3 (AVX2 + FMA): the same kernels vectorised 4 lanes wide.
//   avx512    x86-64-v4 (AVX-512): 8 lanes, the direct power in AVX-512 instructions, the register
//             compaction and the dense two-input kernel.
//   auto      the fastest one this CPU runs (avx512, else avx2, else portable).
//
// Every backend gives the same bits: they perform the same IEEE operations in the same order (the same
// polynomial log / exp / pow, each fused multiply-add explicit, nothing contracted by the compiler;
// docs/evaluator.md#backends). The choice changes speed only.
//
// The choice: the environment variable T3TUNE_EVALUATOR_BACKEND (read at the first evaluation, or by
// ActiveEvaluatorBackend()), or SetEvaluatorBackend() (takes effect for evaluations that start afterwards; call
// it before starting threads that evaluate). An unknown name, or one the CPU cannot run, is an InputError with
// a one-line message.
#pragma once

#include <string>
#include <vector>

namespace t3tune {

inline constexpr const char* kEvaluatorBackendVariable = "T3TUNE_EVALUATOR_BACKEND";

// "portable", "avx2", "avx512" (in that order); "auto" is accepted wherever a name is, but is not listed.
std::vector<std::string> EvaluatorBackendNames();

// Whether this CPU (and this build) runs the backend `name`; when not, *why says so in a few words.
bool EvaluatorBackendSupported(const std::string& name, std::string* why = nullptr);

// The backend "auto" stands for on this CPU.
std::string AutoEvaluatorBackend();

// The active backend's name (never "auto"). The first call reads T3TUNE_EVALUATOR_BACKEND (unset or empty:
// auto) and throws InputError when it names an unknown or unsupported backend.
std::string ActiveEvaluatorBackend();

// Makes `name` (or "auto") the active backend; throws InputError, leaving the active one unchanged, when the
// name is unknown or the CPU cannot run it. `source` names where the name came from, for the message.
void SetEvaluatorBackend(const std::string& name, const std::string& source = "evaluator backend");

}  // namespace t3tune
