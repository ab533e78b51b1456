// The public double batches BatchLog / BatchExp / BatchPowSeries (unit_power.hpp): the kernels of poly_math.hpp
// compiled for plain x86-64, AVX2 + FMA (x86-64-v3) and AVX-512 (x86-64-v4, with avx512_math.hpp's register
// power); the active evaluator backend picks (evaluator_backend.hpp). Same bits on every backend (the
// evaluator inlines the same kernels, see fls_evaluator.cpp).
#include "avx512_math.hpp"
#include "evaluator_backend_internal.hpp"
#include "poly_math.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {
namespace {

using Batch = void (*)(const double* in, int count, double* out);
using PowBatch = void (*)(const UnitPowSeries& s, const double* d, int count, double* out);

// `flatten`: each version inlines the kernels compiled for its own instruction set.
__attribute__((flatten)) void LogPortable(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Log(in, count, out);
}
__attribute__((flatten)) void ExpPortable(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Exp(in, count, out);
}
__attribute__((flatten)) void PowPortable(const UnitPowSeries& s, const double* d, int count, double* out) {
  poly_math::PolyBatchMath::Pow(d, count, s, out);
}

#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__)

__attribute__((target("arch=x86-64-v3"), flatten)) void LogAvx2(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Log(in, count, out);
}
__attribute__((target("arch=x86-64-v4"), flatten)) void LogAvx512(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Log(in, count, out);
}
__attribute__((target("arch=x86-64-v3"), flatten)) void ExpAvx2(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Exp(in, count, out);
}
__attribute__((target("arch=x86-64-v4"), flatten)) void ExpAvx512(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Exp(in, count, out);
}
__attribute__((target("arch=x86-64-v3"), flatten)) void PowAvx2(const UnitPowSeries& s, const double* d, int count,
                                                                double* out) {
  poly_math::PolyBatchMath::Pow(d, count, s, out);
}
__attribute__((target("arch=x86-64-v4"), flatten)) void PowAvx512(const UnitPowSeries& s, const double* d, int count,
                                                                  double* out) {
  poly_math::Avx512BatchMath::Pow(d, count, s, out);
}

// Indexed by fuzzy_internal::BackendIndex.
constexpr Batch kLog[fuzzy_internal::kNumBackends] = {LogPortable, LogAvx2, LogAvx512};
constexpr Batch kExp[fuzzy_internal::kNumBackends] = {ExpPortable, ExpAvx2, ExpAvx512};
constexpr PowBatch kPow[fuzzy_internal::kNumBackends] = {PowPortable, PowAvx2, PowAvx512};

#else

constexpr Batch kLog[fuzzy_internal::kNumBackends] = {LogPortable, LogPortable, LogPortable};
constexpr Batch kExp[fuzzy_internal::kNumBackends] = {ExpPortable, ExpPortable, ExpPortable};
constexpr PowBatch kPow[fuzzy_internal::kNumBackends] = {PowPortable, PowPortable, PowPortable};

#endif

}  // namespace

void BatchLog(const double* in, int count, double* out) { kLog[fuzzy_internal::ActiveBackend()](in, count, out); }
void BatchExp(const double* in, int count, double* out) { kExp[fuzzy_internal::ActiveBackend()](in, count, out); }
void BatchPowSeries(const UnitPowSeries& series, const double* d, int count, double* out) {
  kPow[fuzzy_internal::ActiveBackend()](series, d, count, out);
}

}  // namespace t3tune
