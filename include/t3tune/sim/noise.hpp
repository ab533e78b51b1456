// Seeded Gaussian noise that is the same on every platform and standard library: std::mt19937_64 (whose
// output sequence the standard fixes) and our own Box-Muller transform (std::normal_distribution is
// implementation-defined).
//
//   GaussianNoise n(seed, variance);
//   double w = n.Next();            // N(0, variance); exactly 0 when variance == 0 (no draws consumed)
#pragma once

#include <cstdint>
#include <random>

namespace t3tune {

class GaussianNoise {
 public:
  GaussianNoise() : GaussianNoise(1, 0.0) {}
  GaussianNoise(std::uint64_t seed, double variance) { Reset(seed, variance); }
  void Reset(std::uint64_t seed, double variance);
  double Next();           // one N(0, variance) draw
  double NextStandard();   // one N(0, 1) draw

 private:
  std::mt19937_64 engine_;
  double stddev_ = 0.0;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace t3tune
