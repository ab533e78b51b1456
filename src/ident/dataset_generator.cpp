#include "t3tune/ident/dataset_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "t3tune/ident/gaussian_sampler.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {
namespace {

struct Excitation {
  std::vector<double> frequency;
  std::array<std::vector<double>, 2> phase;
  double amplitude = 0.0;
  double U(int i, double s) const {
    double u = 0.0;
    for (size_t k = 0; k < frequency.size(); ++k) {
      u += amplitude * frequency[k] * std::cos(frequency[k] * s + phase[static_cast<size_t>(i)][k]);
    }
    return u;
  }
};

double Round(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

// Digits for a logged time t: at least `digits`, and enough that the last one's place is at most the control
// period ts. Rows lie whole periods apart, so rounded times stay strictly increasing at any length (with 7
// digits past t = 1e4 s, rows 8 ms apart rounded to 10 ms collided). Below that the default's bytes are
// unchanged.
int TimeDigits(double t, double ts, int digits) {
  if (!(t > 0.0)) return digits;
  const int needed = static_cast<int>(std::floor(std::log10(t)) - std::floor(std::log10(ts))) + 1;
  return std::min(17, std::max(digits, needed));
}

}  // namespace

bool DatasetOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(process_noise_variance >= 0.0) || !std::isfinite(process_noise_variance)) {
    return fail("DatasetOptions::process_noise_variance = " + FormatDouble(process_noise_variance) + "; must be >= 0");
  }
  if (!(measurement_noise_variance >= 0.0) || !std::isfinite(measurement_noise_variance)) {
    return fail("DatasetOptions::measurement_noise_variance = " + FormatDouble(measurement_noise_variance) +
                "; must be >= 0");
  }
  if (!(control_period > 0.0)) return fail("DatasetOptions::control_period must be > 0");
  if (num_experiments < 1) return fail("DatasetOptions::num_experiments must be >= 1");
  if (!(experiment_seconds > 0.0)) return fail("DatasetOptions::experiment_seconds must be > 0");
  if (!(gap_seconds >= 0.0)) return fail("DatasetOptions::gap_seconds must be >= 0");
  if (min_steps_per_row < 1 || max_steps_per_row < min_steps_per_row) {
    return fail("DatasetOptions: need 1 <= min_steps_per_row <= max_steps_per_row");
  }
  if (num_sines < 1) return fail("DatasetOptions::num_sines must be >= 1");
  if (!(min_frequency > 0.0) || !(max_frequency >= min_frequency)) {
    return fail("DatasetOptions: need 0 < min_frequency <= max_frequency");
  }
  if (!(sine_amplitude >= 0.0) || !(initial_range >= 0.0)) {
    return fail("DatasetOptions: sine_amplitude and initial_range must be >= 0");
  }
  if (significant_digits < 4 || significant_digits > 17) {
    return fail("DatasetOptions::significant_digits = " + std::to_string(significant_digits) + "; must be in 4..17");
  }
  return true;
}

RobotDynamics SyntheticRobot(const std::string& name) {
  RobotDynamics r;
  r.d = [](double) { return 0.0; };
  if (name == "smooth") {
    r.F = [](const double* z) { return std::sin(z[0]) + 0.5 * z[1] * z[1] - 0.3 * z[0] * z[1] + 0.5 * std::tanh(z[2]); };
  } else if (name == "saturation") {
    r.F = [](const double* z) { return 2.0 * std::clamp(1.5 * z[0] + z[2], -1.0, 1.0) + 0.5 * z[1]; };
  } else if (name == "product") {
    r.F = [](const double* z) { return z[0] * z[1] * z[2] + 0.5 * z[0]; };
  } else {
    throw std::invalid_argument("SyntheticRobot: unknown robot '" + name + "' (smooth, saturation, product)");
  }
  return r;
}

CsvTable GenerateDataset(const DatasetOptions& o) {
  ChainedPlant plant;
  plant.function = o.function;
  plant.disturbance = o.disturbance;
  RobotDynamics dynamics;
  dynamics.F = [plant](const double* z) { return plant.F(z); };
  dynamics.d = [plant](double t) { return plant.D(t); };
  return GenerateDataset(o, dynamics);
}

CsvTable GenerateDataset(const DatasetOptions& o, const RobotDynamics& plant) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  if (!plant.F || !plant.d) throw std::invalid_argument("GenerateDataset: RobotDynamics::F and ::d must be set");
  GaussianSampler rng(o.seed);
  const double ts = o.control_period;
  const long steps = std::lround(o.experiment_seconds / ts);
  const long period_steps = steps + std::lround(o.gap_seconds / ts);
  const double w_std = std::sqrt(o.process_noise_variance);
  const double v_std = std::sqrt(o.measurement_noise_variance);

  Excitation ex;
  ex.amplitude = o.sine_amplitude;
  for (int k = 0; k < o.num_sines; ++k) {
    const double f = o.num_sines == 1 ? 0.0 : static_cast<double>(k) / (o.num_sines - 1);
    ex.frequency.push_back(o.min_frequency * std::pow(o.max_frequency / o.min_frequency, f));
  }

  std::vector<std::vector<double>> cols(7);
  for (int e = 0; e < o.num_experiments; ++e) {
    for (auto& ph : ex.phase) {
      ph.clear();
      for (int k = 0; k < o.num_sines; ++k) ph.push_back(rng.Uniform(0.0, 2.0 * M_PI));
    }
    const long step0 = e * period_steps;
    auto input = [&](long j, double* u) {  // held over [j, j + 1) control periods
      const double s = static_cast<double>(j) * ts;
      u[0] = ex.U(0, s);
      u[1] = ex.U(1, s);
    };
    auto rhs_with = [&](const double* u, double w) {
      // The chained form (z3' = F(z) + z2 u1 + d(t) + w), summed in ChainedPlant::Derivative's order.
      return [&plant, u, w](double t, const double* z, double* dz) {
        dz[0] = u[0];
        dz[1] = u[1];
        dz[2] = plant.F(z) + z[1] * u[0] + plant.d(t) + w;
      };
    };
    // z3(0) from a backward noise-free integration that ends at a random z3(T).
    std::array<double, 3> z = {rng.Uniform(-o.initial_range, o.initial_range),
                               rng.Uniform(-o.initial_range, o.initial_range), 0.0};
    const double z3_end = rng.Uniform(-o.initial_range, o.initial_range);
    std::array<double, 3> zb = z;
    double u[2];
    for (long j = 0; j < steps; ++j) {
      input(j, u);
      Rk4Step<3>(rhs_with(u, 0.0), static_cast<double>(step0 + j) * ts, ts, zb.data());
    }
    zb[2] = z3_end;
    for (long j = steps - 1; j >= 0; --j) {
      input(j, u);
      Rk4Step<3>(rhs_with(u, 0.0), static_cast<double>(step0 + j + 1) * ts, -ts, zb.data());
    }
    z[2] = zb[2];
    // Forward run with noise, logging at irregular steps.
    long next_row = 0;
    for (long j = 0; j <= steps; ++j) {
      input(j, u);
      const double t = static_cast<double>(step0 + j) * ts;
      if (j == next_row) {
        const double values[7] = {t,
                                  z[0] + v_std * rng.Normal(),
                                  z[1] + v_std * rng.Normal(),
                                  z[2] + v_std * rng.Normal(),
                                  u[0],
                                  u[1],
                                  plant.F(z.data()) + plant.d(t)};
        cols[0].push_back(Round(t, TimeDigits(t, ts, o.significant_digits)));
        for (int c = 1; c < 7; ++c) cols[static_cast<size_t>(c)].push_back(Round(values[c], o.significant_digits));
        next_row += rng.UniformInt(o.min_steps_per_row, o.max_steps_per_row);
      }
      if (j == steps) break;
      const double w = w_std * rng.Normal();
      Rk4Step<3>(rhs_with(u, w), t, ts, z.data());
    }
  }
  CsvTable table;
  const char* names[7] = {"t", "z1", "z2", "z3", "u1", "u2", "F_true"};
  for (int c = 0; c < 7; ++c) table.AddColumn(names[c], std::move(cols[static_cast<size_t>(c)]));
  return table;
}

}  // namespace t3tune
