// The draws of generated scenario ensembles (tuning spec `scenarios.generate`): every member m has its own
// SplitMix64 stream, seeded from (seed, m) alone, and draws its keys in the spec's order. So a member's values
// do not depend on the count (the first 10 members of a 4 096 ensemble are the 10 of a 10 ensemble), nor on the
// platform: the integer-to-double maps are ours; the normal draw uses std::log, std::sqrt and std::cos.
#pragma once

#include <cstdint>

namespace t3tune {

// Member m's initial state: SplitMix64(seed) xor (m * 0xD1B54A32D192ED03).
std::uint64_t MemberSampleState(std::uint64_t seed, std::uint64_t member);
// lower + (upper - lower) * u, u = (next >> 11) * 2^-53 in [0, 1).
double SampleUniform(std::uint64_t* state, double lower, double upper);
// Box-Muller from two draws: mean + stddev * sqrt(-2 ln u1) * cos(2 pi u2), u1 = ((next >> 11) + 1) * 2^-53 in
// (0, 1], u2 as SampleUniform's u.
double SampleNormal(std::uint64_t* state, double mean, double stddev);
// An index in [0, n): next mod n (n > 0; the bias is below n * 2^-64).
std::uint64_t SampleIndex(std::uint64_t* state, std::uint64_t n);

}  // namespace t3tune
