// Synthetic identification logs of the chained-form plant (docs/definitions.md#plant-and-reference), integrated open loop with RK4
// under persistently exciting inputs, in the log format of docs/formats.md#log-csv plus an F_true column.
//
//   DatasetOptions o;                       // case-study F and d, 40 experiments of 0.5 s
//   o.process_noise_variance = 0.05;
//   CsvTable log = GenerateDataset(o);      // t, z1, z2, z3, u1, u2, F_true
//   WriteCsvAtomic("log.csv", log);
//
// Inputs: u_i(t) = sum_k b * w_k * cos(w_k * s + phi_ik), s = time since the experiment started, with
// num_sines frequencies w_k spaced geometrically in [min_frequency, max_frequency] rad/s and random
// phases, so z_i moves by about +-b per sine around z_i(0). u is held over each control period (ZOH).
// The z3 mode is unstable (z3' = z3 + ...): one long open-loop run blows up like e^t, so the log is
// several short experiments separated by time gaps (the log reader splits there), and each experiment's
// z3(0) is found by integrating the noise-free plant backward from a random end value, which keeps z3
// of the order of F along the whole experiment.
// Noise: process noise w ~ N(0, process_noise_variance) on z3', held over each control period;
// measurement noise N(0, measurement_noise_variance) added to the logged z1, z2, z3 (u is logged exactly).
// F_true = F(z) + d(t) at the true (noise-free) state: the clean truth of the identification target
// y = z3' - z2*u1 (= F + d + w).
// Sampling is irregular: consecutive rows are min_steps..max_steps control periods apart.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/dynamics/chained_plant.hpp"

namespace t3tune {

struct DatasetOptions {
  PlantFunction function = PlantFunction::kCaseStudy;
  Disturbance disturbance = Disturbance::kCaseStudy;
  double process_noise_variance = 0.0;        // w on z3'
  double measurement_noise_variance = 1e-4;   // on the logged z1, z2, z3 (std 0.01)
  double control_period = 1e-3;               // s; RK4 step and noise hold
  int num_experiments = 40;
  double experiment_seconds = 0.5;
  double gap_seconds = 0.1;                   // between experiments (> 5 sampling steps)
  int min_steps_per_row = 8, max_steps_per_row = 12;
  int num_sines = 4;
  double min_frequency = 1.0, max_frequency = 8.0;  // rad/s
  double sine_amplitude = 0.3;                // b: state excursion per sine
  double initial_range = 1.0;                 // z1(0), z2(0), z3(end) ~ U(-r, r)
  int significant_digits = 7;                 // logged values are rounded to this many digits; times to at
                                              // least enough that the last one's place is <= control_period
  std::uint64_t seed = 1;
  bool IsValid(std::string* why) const;
};

// The unknown part of a chained-form robot, z3' = F(z) + z2 u1 + d(t) (+ w): any F and d, for synthetic
// robots other than the built-in plants.
struct RobotDynamics {
  std::function<double(const double* z)> F;  // z = (z1, z2, z3)
  std::function<double(double t)> d;
};

// Throws std::invalid_argument when !options.IsValid. The first form uses options.function and
// options.disturbance; the second ignores them and integrates `dynamics`.
CsvTable GenerateDataset(const DatasetOptions& options);
CsvTable GenerateDataset(const DatasetOptions& options, const RobotDynamics& dynamics);

// Synthetic robots with F of other shapes than the case study's (d = 0), for tests, benchmarks and
// selection studies:
//   "smooth":     sin(z1) + 0.5 z2^2 - 0.3 z1 z2 + 0.5 tanh(z3)
//   "saturation": 2 clamp(1.5 z1 + z3, -1, 1) + 0.5 z2        (a hard saturation)
//   "product":    z1 z2 z3 + 0.5 z1                           (a product term)
// Throws std::invalid_argument for another name.
RobotDynamics SyntheticRobot(const std::string& name);
constexpr const char* kSyntheticRobots[] = {"smooth", "saturation", "product"};

}  // namespace t3tune
