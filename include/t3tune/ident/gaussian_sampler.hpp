// Reproducible standard normal numbers: std::mt19937_64 (fully specified by the C++ standard) with our own
// Box-Muller transform, because std::normal_distribution's algorithm differs between standard libraries and
// would make committed datasets depend on the compiler.
//
//   GaussianSampler g(42);
//   double w = std::sqrt(variance) * g.Normal();
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace t3tune {

class GaussianSampler {
 public:
  explicit GaussianSampler(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Integer uniform in [lo, hi] (the modulo bias is below 2^-50 for small ranges).
  int UniformInt(int lo, int hi) { return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1)); }

  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]: log is finite
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace t3tune
