#include "t3tune/sim/noise.hpp"

#include <cmath>

namespace t3tune {

void GaussianNoise::Reset(std::uint64_t seed, double variance) {
  engine_.seed(seed);
  stddev_ = variance > 0.0 ? std::sqrt(variance) : 0.0;
  has_spare_ = false;
  spare_ = 0.0;
}

double GaussianNoise::NextStandard() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Two uniforms from the top 53 bits: u1 in (0, 1] (log is finite), u2 in [0, 1).
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * kScale;
  const double u2 = static_cast<double>(engine_() >> 11) * kScale;
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * M_PI * u2;
  spare_ = r * std::sin(angle);
  has_spare_ = true;
  return r * std::cos(angle);
}

double GaussianNoise::Next() { return stddev_ > 0.0 ? stddev_ * NextStandard() : 0.0; }

}  // namespace t3tune
