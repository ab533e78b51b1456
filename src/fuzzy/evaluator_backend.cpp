// The evaluator backend's selection (include/t3tune/fuzzy/evaluator_backend.hpp): a name table, a CPU check
// and one process-wide atomic index that the double kernels' dispatch reads.
#include "t3tune/fuzzy/evaluator_backend.hpp"

#include <atomic>
#include <cstdlib>

#include "evaluator_backend_internal.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {
namespace {

using fuzzy_internal::BackendIndex;

struct BackendInfo {
  const char* name;
  const char* requirement;  // what the CPU must have, for messages
};
constexpr BackendInfo kBackends[fuzzy_internal::kNumBackends] = {
    {"portable", "x86-64"}, {"avx2", "AVX2 and FMA (x86-64-v3)"}, {"avx512", "AVX-512 (x86-64-v4)"}};

bool CpuRuns(BackendIndex b) {
  if (b == fuzzy_internal::kPortableBackend) return true;
#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__)
  // libgcc's check includes the OS's XSAVE state (XGETBV), not only the CPUID bits.
  __builtin_cpu_init();
  if (b == fuzzy_internal::kAvx2Backend) return __builtin_cpu_supports("x86-64-v3");
  return __builtin_cpu_supports("x86-64-v4");
#else
  return false;  // only the portable variant is compiled
#endif
}

BackendIndex AutoBackend() {
  if (CpuRuns(fuzzy_internal::kAvx512Backend)) return fuzzy_internal::kAvx512Backend;
  if (CpuRuns(fuzzy_internal::kAvx2Backend)) return fuzzy_internal::kAvx2Backend;
  return fuzzy_internal::kPortableBackend;
}

// -1: not found.
int Find(const std::string& name) {
  for (int b = 0; b < fuzzy_internal::kNumBackends; ++b) {
    if (name == kBackends[b].name) return b;
  }
  return -1;
}

std::string Choices() {
  std::string s = "auto";
  for (const BackendInfo& b : kBackends) s += std::string(", ") + b.name;
  return s;
}

BackendIndex Resolve(const std::string& name, const std::string& source) {
  if (name == "auto") return AutoBackend();
  const int b = Find(name);
  if (b < 0) {
    throw InputError(source + ": unknown evaluator backend '" + name + "' (expected " + Choices() + ")");
  }
  if (!CpuRuns(static_cast<BackendIndex>(b))) {
    throw InputError(source + ": evaluator backend '" + name + "' needs " + kBackends[b].requirement +
                     ", which this CPU does not have (it runs " + kBackends[AutoBackend()].name + ")");
  }
  return static_cast<BackendIndex>(b);
}

BackendIndex FromEnvironment() {
  const char* value = std::getenv(kEvaluatorBackendVariable);
  if (value == nullptr || *value == '\0') return AutoBackend();
  return Resolve(value, kEvaluatorBackendVariable);
}

// -1 until the first use reads the environment (a bad value throws there, and is read again next time).
std::atomic<int> g_active{-1};

}  // namespace

fuzzy_internal::BackendIndex fuzzy_internal::ActiveBackend() {
  int b = g_active.load(std::memory_order_relaxed);
  if (b < 0) {
    int unset = -1;
    g_active.compare_exchange_strong(unset, FromEnvironment(), std::memory_order_relaxed);
    b = g_active.load(std::memory_order_relaxed);
  }
  return static_cast<BackendIndex>(b);
}

std::vector<std::string> EvaluatorBackendNames() {
  std::vector<std::string> names;
  for (const BackendInfo& b : kBackends) names.emplace_back(b.name);
  return names;
}

bool EvaluatorBackendSupported(const std::string& name, std::string* why) {
  try {
    Resolve(name, "backend");
    return true;
  } catch (const InputError& e) {
    if (why != nullptr) *why = e.what();
    return false;
  }
}

std::string AutoEvaluatorBackend() { return kBackends[AutoBackend()].name; }

std::string ActiveEvaluatorBackend() { return kBackends[fuzzy_internal::ActiveBackend()].name; }

void SetEvaluatorBackend(const std::string& name, const std::string& source) {
  const BackendIndex b = Resolve(name, source);
  g_active.store(b, std::memory_order_relaxed);
}

}  // namespace t3tune
