// Start points for multi-start tuning: start 0 is the given initial point, starts 1..n-1 a Latin hypercube in
// the normalised box [0, 1]^d drawn from `seed` (one stratum per start in every coordinate, a uniform offset
// inside it). The generator is SplitMix64 with our own integer-to-double and shuffle, so the design is the same
// bytes on every platform and standard library.
#pragma once

#include <cstdint>
#include <vector>

namespace t3tune {

std::vector<std::vector<double>> MakeStartDesign(const std::vector<double>& initial_unit, int num_starts,
                                                 std::uint64_t seed);

// The SplitMix64 step (Steele, Lea, Flood 2014); also used to derive per-start NLopt seeds.
std::uint64_t SplitMix64(std::uint64_t* state);

}  // namespace t3tune
