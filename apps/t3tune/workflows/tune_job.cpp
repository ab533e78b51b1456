#include "workflows/tune_job.hpp"

#include <filesystem>
#include <thread>

#include "t3tune/core/input_error.hpp"

namespace t3tune {

std::string DefaultTuneSpecPath() {
  const std::string local = "tuning/paper.yaml";
  if (std::filesystem::exists(local)) return local;
  return std::string(T3TUNE_SOURCE_DIR) + "/" + local;
}

TuneOptions TuneOptionsFor(const TuningSpec& spec, const TuneOverrides& o, const std::string& spec_name) {
  TuneOptions options = spec.options;
  if (!o.algorithm.empty() && !StringToTuneAlgorithm(o.algorithm, &options.algorithm)) {
    throw InputError("--algorithm: unknown algorithm '" + o.algorithm + "' (expected one of " +
                     TuneAlgorithmNames() + ")");
  }
  const unsigned hw = std::thread::hardware_concurrency();
  options.num_threads = o.threads > 0 ? o.threads : static_cast<int>(hw > 0 ? hw : 1);
  if (o.seed >= 0) options.seed = static_cast<std::uint64_t>(o.seed);
  if (o.max_evaluations > 0) options.max_evaluations = o.max_evaluations;
  if (o.starts > 0) options.num_starts = o.starts;
  if (o.max_time >= 0.0) options.max_wall_seconds = o.max_time;
  if (o.checkpoint_interval >= 0.0) options.checkpoint_interval_seconds = o.checkpoint_interval;
  if (o.resume && o.out_dir.empty()) throw InputError("--resume: needs the output directory of the run to resume");
  options.checkpoint_path = o.out_dir.empty() ? "" : o.out_dir + "/checkpoint.jsonl";
  options.history_path = o.out_dir.empty() ? "" : o.out_dir + "/history.csv";
  options.resume = o.resume;
  options.show_progress = o.show_progress;
  std::string why;
  if (!options.IsValid(&why)) throw InputError(spec_name + " (with the command-line overrides): " + why);
  return options;
}

}  // namespace t3tune
