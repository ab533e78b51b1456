// The public double batches BatchLog / BatchExp / BatchPowSeries (unit_power.hpp): the vectorised kernels of
// poly_math.hpp compiled for AVX2 + FMA (x86-64-v3) and AVX-512 (x86-64-v4), and avx512_math.hpp's direct
// power for AVX-512, by GCC function multiversioning, chosen at load time; the C library elsewhere. (The
// evaluator inlines the same kernels, see fls_evaluator.cpp.)
#include <cmath>

#include "avx512_math.hpp"
#include "poly_math.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {
namespace {

#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__)

__attribute__((target("default"))) void LogKernel(const double* in, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::log(in[i]);
}
__attribute__((target("arch=x86-64-v3"))) void LogKernel(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Log(in, count, out);
}
__attribute__((target("arch=x86-64-v4"))) void LogKernel(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Log(in, count, out);
}
__attribute__((target("default"))) void ExpKernel(const double* in, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::exp(in[i]);
}
__attribute__((target("arch=x86-64-v3"))) void ExpKernel(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Exp(in, count, out);
}
__attribute__((target("arch=x86-64-v4"))) void ExpKernel(const double* in, int count, double* out) {
  poly_math::PolyBatchMath::Exp(in, count, out);
}

__attribute__((target("default"))) void PowKernel(const UnitPowSeries& s, const double* d, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::pow(d[i], s.p);
}
__attribute__((target("arch=x86-64-v4"))) void PowKernel(const UnitPowSeries& s, const double* d, int count,
                                                         double* out) {
  poly_math::Avx512BatchMath::Pow(d, count, s, out);
}
__attribute__((target("default"))) bool PowKernelIsDirect() { return false; }
__attribute__((target("arch=x86-64-v4"))) bool PowKernelIsDirect() { return true; }

#else

void PowKernel(const UnitPowSeries& s, const double* d, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::pow(d[i], s.p);
}
bool PowKernelIsDirect() { return false; }
void LogKernel(const double* in, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::log(in[i]);
}
void ExpKernel(const double* in, int count, double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::exp(in[i]);
}

#endif

}  // namespace

void BatchLog(const double* in, int count, double* out) { LogKernel(in, count, out); }
void BatchExp(const double* in, int count, double* out) { ExpKernel(in, count, out); }
void BatchPowSeries(const UnitPowSeries& series, const double* d, int count, double* out) {
  PowKernel(series, d, count, out);
}
bool BatchPowSeriesIsDirect() { return PowKernelIsDirect(); }

}  // namespace t3tune
