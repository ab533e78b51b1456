#include "t3tune/tune/scenario_sampling.hpp"

#include <cmath>

#include "t3tune/tune/start_design.hpp"

namespace t3tune {

std::uint64_t MemberSampleState(std::uint64_t seed, std::uint64_t member) {
  std::uint64_t s = seed;
  return SplitMix64(&s) ^ (member * 0xD1B54A32D192ED03ULL);
}

double SampleUniform(std::uint64_t* state, double lower, double upper) {
  const double u = static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-53;
  return lower + (upper - lower) * u;
}

double SampleNormal(std::uint64_t* state, double mean, double stddev) {
  const double u1 = static_cast<double>((SplitMix64(state) >> 11) + 1) * 0x1.0p-53;
  const double u2 = static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-53;
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  return mean + stddev * (std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2));
}

std::uint64_t SampleIndex(std::uint64_t* state, std::uint64_t n) { return SplitMix64(state) % n; }

}  // namespace t3tune
