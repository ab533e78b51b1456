// The samples an FLS is fitted to, prepared from a log (docs/formats.md#log-csv):
// - model inputs by column name (any log column, including t; never F_true);
// - the target y = z3' - z2*u1, z3' from the smoothing differentiator per segment (equation error);
// - the measured z3, its smoothed value, z2, u1 and t (output error integrates between samples);
// - F_true when the log has it (only for reporting, never fitted);
// - a train/validation split by time blocks: block b = floor((t - t_0) / block_seconds) is validation
//   when b % validation_every == validation_every - 1 (every 5th block by default: 20 %);
// - runs: maximal stretches of consecutive samples inside one segment and one block.
#pragma once

#include <string>
#include <vector>

#include "t3tune/core/enum_names.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/smoothing_differentiator.hpp"

namespace t3tune {

// Which quantity is fitted.
//   kPlant: y = z3' - z2*u1 = F(z) + d, the plant frame (docs/identification.md; the default);
//   kError: y = e3' - e2*u1d - z2*(u1 - u1d) = F(z) - F(zd) + d, the error frame of the closed loop, which is
//           what the controller's estimator needs (docs/definitions.md#plant-and-reference). The log must have e1, e2, e3 (measured
//           z - zd); u1d = exp(-5 t) is the reference input (sim/reference.hpp); F_true, when present, is
//           read as the truth of that quantity. Only the equation-error method uses it.
enum class IdentFrame { kPlant, kError };
inline constexpr EnumName<IdentFrame> kIdentFrameNames[] = {
    {IdentFrame::kPlant, "plant"}, {IdentFrame::kError, "error"}};
T3TUNE_ENUM_FUNCTIONS(IdentFrame, kIdentFrameNames)

struct IdentSplitOptions {
  double block_seconds = 0.5;  // > 0
  int validation_every = 5;    // 0: no validation; 1 is not allowed (nothing to train on); else >= 2
  bool IsValid(std::string* why) const;
};

struct IdentData {
  struct Run {
    int begin = 0, end = 0;  // samples [begin, end)
    bool validation = false;
  };
  std::string source;
  std::vector<std::string> input_names;
  std::vector<double> x;                     // row-major: sample * NumInputs() + input
  std::vector<std::vector<double>> columns;  // the same values per input: columns[input][sample]
  std::vector<double> y;                     // target
  std::vector<double> truth;                 // F_true per sample, or empty
  std::vector<double> t, z3, z3_smooth, z2, u1;
  std::vector<char> validation;              // per sample
  std::vector<Run> runs;
  int num_segments = 0;

  int NumInputs() const { return static_cast<int>(input_names.size()); }
  int NumSamples() const { return static_cast<int>(y.size()); }
  bool HasTruth() const { return !truth.empty(); }
  int StateInput() const;  // index of the input named z3, or -1
  // Fills `columns` and `runs` from x, t, validation (for data built by hand: one segment).
  void Finalise();
};

// The differentiator's half-window chosen from the data: generalised cross-validation of the smoothed
// differentiated state (z3; e3 in the error frame) over every segment,
//   GCV(h) = mean_k (x_k - value_k)^2 / (1 - mean_k leverage_k)^2,
// the candidate with the lowest GCV wins. GCV targets the smoothed value; the derivative's best window is
// somewhat wider, so this errs on the side of less smoothing.
struct DifferentiatorWindowChoice {
  std::vector<double> candidates;  // half-windows in median steps
  std::vector<double> gcv;         // per candidate (units of the state squared)
  double chosen = 0.0;
};
DifferentiatorWindowChoice ChooseDifferentiatorWindow(const IdentLog& log, int degree,
                                                      const std::vector<double>& candidates = {3, 4, 6, 8, 12, 16},
                                                      IdentFrame frame = IdentFrame::kPlant);

// Throws InputError (naming the log's file and header line) for unknown or forbidden inputs.
IdentData PrepareIdentData(const IdentLog& log, const std::vector<std::string>& inputs,
                           const SmoothingDifferentiatorOptions& differentiator, const IdentSplitOptions& split,
                           IdentFrame frame = IdentFrame::kPlant);

}  // namespace t3tune
