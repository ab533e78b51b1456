#include "t3tune/tune/start_design.hpp"

#include <stdexcept>

namespace t3tune {

std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

double Uniform01(std::uint64_t* state) { return static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<std::vector<double>> MakeStartDesign(const std::vector<double>& initial_unit, int num_starts,
                                                 std::uint64_t seed) {
  if (num_starts < 1) throw std::invalid_argument("MakeStartDesign: num_starts must be >= 1");
  const size_t dim = initial_unit.size();
  const int m = num_starts - 1;  // points in the hypercube
  std::vector<std::vector<double>> design(static_cast<size_t>(num_starts), std::vector<double>(dim));
  design[0] = initial_unit;
  std::uint64_t state = seed;
  std::vector<int> perm(static_cast<size_t>(m));
  for (size_t d = 0; d < dim; ++d) {
    for (int i = 0; i < m; ++i) perm[static_cast<size_t>(i)] = i;
    for (int i = m - 1; i > 0; --i) {  // Fisher-Yates with our own bounded draw
      const int j = static_cast<int>(SplitMix64(&state) % static_cast<std::uint64_t>(i + 1));
      std::swap(perm[static_cast<size_t>(i)], perm[static_cast<size_t>(j)]);
    }
    for (int i = 0; i < m; ++i) {
      design[static_cast<size_t>(i + 1)][d] = (perm[static_cast<size_t>(i)] + Uniform01(&state)) / m;
    }
  }
  return design;
}

}  // namespace t3tune
