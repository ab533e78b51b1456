// The public double batches BatchLog / BatchExp / BatchPowSeries (unit_power.hpp): the vectorised kernels of
// poly_math.hpp compiled for AVX2 + FMA (x86-64-v3) and AVX-512 (x86-64-v4), and avx512_math.hpp's direct
// power for AVX-512, the C library for the portable backend; the active evaluator backend picks
// (evaluator_backend.hpp). (The evaluator inlines the same kernels, see fls_evaluator.cpp.)
#include <cmath>

#include "avx512_math.hpp"
#include "evaluator_backend_internal.hpp"
#include "poly_math.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {
namespace {

using Batch = void (*)(const double* in, int count, double* out);
using PowBatch = void (*)(const UnitPowSeries& s, const double* d, int count, double* out);

void StdLog(const double* in, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::log(in[i]);
}
void StdExp(const double* in, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::exp(in[i]);
}
void StdPow(const UnitPowSeries& s, const double* d, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::pow(d[i], s.p);
}

#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__)

__attribute__((target("arch=x86-64-v3"))) void LogAvx2(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Log(in, count, out);
}
__attribute__((target("arch=x86-64-v4"))) void LogAvx512(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Log(in, count, out);
}
__attribute__((target("arch=x86-64-v3"))) void ExpAvx2(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Exp(in, count, out);
}
__attribute__((target("arch=x86-64-v4"))) void ExpAvx512(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Exp(in, count, out);
}
__attribute__((target("arch=x86-64-v4"))) void PowAvx512(const UnitPowSeries& s, const double* d, int count,
                                                         double* out) {
  poly_math::Avx512BatchMath::Pow(d, count, s, out);
}

// Indexed by fuzzy_internal::BackendIndex.
constexpr Batch kLog[fuzzy_internal::kNumBackends] = {StdLog, LogAvx2, LogAvx512};
constexpr Batch kExp[fuzzy_internal::kNumBackends] = {StdExp, ExpAvx2, ExpAvx512};
constexpr PowBatch kPow[fuzzy_internal::kNumBackends] = {StdPow, StdPow, PowAvx512};

#else

constexpr Batch kLog[fuzzy_internal::kNumBackends] = {StdLog, StdLog, StdLog};
constexpr Batch kExp[fuzzy_internal::kNumBackends] = {StdExp, StdExp, StdExp};
constexpr PowBatch kPow[fuzzy_internal::kNumBackends] = {StdPow, StdPow, StdPow};

#endif

}  // namespace

void BatchLog(const double* in, int count, double* out) { kLog[fuzzy_internal::ActiveBackend()](in, count, out); }
void BatchExp(const double* in, int count, double* out) { kExp[fuzzy_internal::ActiveBackend()](in, count, out); }
void BatchPowSeries(const UnitPowSeries& series, const double* d, int count, double* out) {
  kPow[fuzzy_internal::ActiveBackend()](series, d, count, out);
}
bool BatchPowSeriesIsDirect() { return fuzzy_internal::ActiveBackend() == fuzzy_internal::kAvx512Backend; }

}  // namespace t3tune
