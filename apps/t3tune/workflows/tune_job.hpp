// What `t3tune tune` and the Python module's tune() share: the spec's options with the front end's overrides,
// validated, and the default spec's location.
//
//   TuningSpec spec = ReadTuningSpec(DefaultTuneSpecPath());
//   TuneOverrides ov;  ov.threads = 2;  ov.out_dir = "runs/tune";
//   TuneOptions options = TuneOptionsFor(spec, ov, spec.path);   // InputError naming the spec
#pragma once

#include <string>

#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace t3tune {

// Each field replaces the spec's value when set (a value <= 0, a negative seed or time, an empty string: unset).
struct TuneOverrides {
  std::string algorithm;
  int threads = 0;               // 0: every core
  int max_evaluations = 0;
  int starts = 0;
  long long seed = -1;
  double max_time = -1.0;        // seconds; 0 = no limit
  double checkpoint_interval = -1.0;
  std::string out_dir;           // checkpoint in OUT_DIR/checkpoint.jsonl, history.csv streamed there; empty: none
  bool resume = false;           // needs out_dir
  bool show_progress = true;     // the tuner's own line on stderr (only on a terminal)
};

// tuning/paper.yaml in the working directory, else the source tree's.
std::string DefaultTuneSpecPath();

// InputError("<spec name> (with the command-line overrides): ...") when the result is invalid.
TuneOptions TuneOptionsFor(const TuningSpec& spec, const TuneOverrides& overrides, const std::string& spec_name);

}  // namespace t3tune
