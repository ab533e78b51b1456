// The paper's Table 2 experiment in closed loop, made fair:
//
//  1. one identification log (a closed-loop run of the default controller, ClosedLoopIdentLog);
//  2. each estimator type (T1, T2, T3) identified ON ITS OWN from that log with the same IdentifyOptions (only
//     the type differs): no type is derived from another type's fitted model;
//  3. each identified model placed in the controller with
//     - `common` gains: one untuned set (the configured controller's, by default the default preset), or
//     - `tuned` gains: the tuning spec re-tuned with that type's model in the loop (same budget per type);
//  4. closed-loop rollouts over a log-spaced sweep of noise intensities, process noise and measurement noise
//     swept separately, `seeds` rollouts per cell. Seed k changes the initial error (e(0) = base + spread N(0, 1)
//     per component), the process-noise and the measurement-noise streams, and is the same for every type and
//     gains mode (the cells are paired);
//  5. per cell: mean and 95 % interval of the estimation RMSE (whole horizon, t < 2 s, t >= 2 s), of the
//     trivial estimate 0 over the same windows, and of the tracking RMSE; the Wilcoxon signed-rank test of each
//     type against the previous one in `types` (T2 vs T1, T3 vs T2) on the paired per-seed values.
//
// Noise intensity (a two-sided power spectral density, independent of Ts): white process noise of intensity
// q [(z3 unit / s)^2 / Hz = unit^2 / s] enters z3' held over each Ts with variance q / Ts; white measurement noise
// of intensity r [unit^2 s = unit^2 / Hz] is averaged over each Ts and added to each measured z_i with variance
// r / Ts. The estimation truth is Delta = F(z) - F(zd) + d (clean); the tracking error is the true e.
//
//   IdentLog log = ParseIdentLog(FormatCsv(ClosedLoopIdentLog(1)), "closed-loop log");
//   Table2Options o;                     // T1/T2/T3, 5 + 5 intensities, 20 seeds, common gains
//   Table2Result r = RunTable2Experiment(log, o);
//   std::puts(r.FormatTable().c_str());
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/sim/scenario.hpp"
#include "workflows/paired_statistics.hpp"

namespace t3tune {

enum class Table2Gains { kCommon, kTuned };
const char* Table2GainsToString(Table2Gains g);  // "common", "tuned"

enum class NoiseKind { kProcess, kMeasurement };
const char* NoiseKindToString(NoiseKind k);  // "process", "measurement"

// The log every type is identified from: the default controller on the case study, process noise of intensity
// 5e-5 unit^2/s (variance 0.05 per Ts = 1 ms), the logged z with measurement noise of variance 1e-4, columns
// t, z1..z3, u1, u2, e1..e3, F_true (F_true = the clean Delta). `plant` replaces the case study's F + d (the
// Table 2 sensitivity's second plant is logged the same way). Throws std::runtime_error if the run diverges.
CsvTable ClosedLoopIdentLog(std::uint64_t seed, const PlantPtr& plant = CaseStudyPlant());

// The identification of the controller's estimator from ClosedLoopIdentLog (error frame, inputs e1, e3, 5 x 5
// MFs, 1 thread) for `type`: what the main job and the Table 2 experiment use.
IdentifyOptions EstimatorIdentifyOptions(FlsType type);

struct Table2Options {
  std::vector<FlsType> types = {FlsType::kT1, FlsType::kT2, FlsType::kT3};
  // Intensities (0 allowed) of each sweep; an empty list skips that kind.
  std::vector<double> process_intensities = {0.0, 1e-4, 1e-3, 1e-2, 1e-1};        // [unit^2 / s]
  std::vector<double> measurement_intensities = {0.0, 1e-7, 1e-6, 1e-5, 1e-4};    // [unit^2 s]
  int seeds = 20;
  std::uint64_t first_seed = 1;
  double initial_error_spread = 0.1;  // standard deviation of the per-seed perturbation of e(0) (>= 0)
  std::vector<Table2Gains> gains = {Table2Gains::kCommon};
  ControllerConfig controller = MakeControllerConfig(ControllerPreset::kDefault);  // the common gains
  IdentifyOptions identify = EstimatorIdentifyOptions(FlsType::kT3);  // the type is replaced per type
  std::string tuning_spec;     // kTuned: the spec re-tuned per type (its scenarios' estimators replaced)
  int tune_evaluations = 60;   // kTuned: budget per type
  Scenario scenario;           // the case study; initial error, noise and seeds replaced per rollout
  double window_split = 2.0;   // [s]: the early window is t < split, the late one t >= split
  int threads = 0;             // 0: OpenMP default
  bool IsValid(std::string* why) const;
};

// What each type's identification gave (recorded: the fairness of the experiment is checkable).
struct Table2Identification {
  FlsType type = FlsType::kT3;
  FlsModel model;
  IdentifyOptions options;
  double train_rmse = 0.0, validation_rmse = 0.0, validation_truth_rmse = 0.0;
  int iterations = 0;
  double seconds = 0.0;
};

struct Table2Tuning {
  FlsType type = FlsType::kT3;
  ControllerGains gains;
  double initial_cost = 0.0, best_cost = 0.0;
  int evaluations = 0;
};

struct Table2Metric {
  std::vector<double> values;  // per seed
  MeanInterval summary;
};

struct Table2Cell {
  Table2Gains gains;
  NoiseKind kind;
  double intensity;   // [unit^2/s] (process) or [unit^2 s] (measurement)
  double variance;    // per sample: intensity / Ts
  FlsType type;
  Table2Metric estimation, estimation_early, estimation_late;  // FLS estimate vs clean Delta
  Table2Metric trivial_early, trivial_late;                    // the estimate 0 on the same samples
  Table2Metric tracking, tracking_late;                        // |e| RMSE, whole horizon and t >= split
  int diverged = 0;   // rollouts that diverged (their metrics still count, over the samples before it)
  // The paired test against the previous type in Table2Options::types at the same (gains, kind, intensity).
  bool compared = false;
  FlsType compared_with = FlsType::kT1;
  WilcoxonResult estimation_test, tracking_test;
};

struct Table2Result {
  std::vector<Table2Identification> identifications;  // one per type, in Table2Options::types order
  std::vector<Table2Tuning> tunings;                   // one per type when kTuned ran
  std::vector<Table2Cell> cells;  // gains outer, then kind, intensity, type
  double window_split = 2.0;
  double wall_seconds = 0.0;
  int rollouts = 0;
  std::string FormatTable() const;  // one block per gains mode and noise kind
  CsvTable ToCsv() const;           // one row per cell
  nlohmann::json ToJson() const;    // everything, per-seed values included
  const Table2Cell* Find(Table2Gains gains, NoiseKind kind, double intensity, FlsType type) const;
};

// The paper's Table 2 value for (type, variance in {0, 0.05, 0.1}), or a negative number when the paper has none.
double PaperTable2Rmse(FlsType type, double variance);

// The readings of the paper's "noise variance" v on the intensity scale (docs/paper_reading.md):
// per-sample variance at Ts = 1 ms (intensity v * 1e-3) and intensity itself (variance per second, v).
double PaperVarianceAsPerSampleIntensity(double variance);

// Throws InputError for invalid options or a log the identification cannot use.
Table2Result RunTable2Experiment(const IdentLog& log, const Table2Options& options);

}  // namespace t3tune
