// The controller's tracking target under measurement noise (docs/controller.md, "The hold-manifold law"): the
// case study with the given controller at measurement noise intensities r in {0, 1e-6, 1e-4} unit^2 s (1e-4 is
// the paper's largest "variance" 0.1 read per sample at Ts = 1 ms) over `seeds` distinct noise seeds, beside the
// best oracle at the same noise (workflows/noise_evaluation.hpp): mean tracking RMSE [0, 10] s, total variation
// of u, their per-seed ratios to the oracle, each with a 95 % interval.
// Usage: hold_manifold_bench [preset=default] [target=hold_manifold] [normalised=1] [tuned=tuned.json]
//                            [spec=tuning/hold_manifold.yaml] [GAIN=VALUE ...] [seeds=N] [threads=N]
// `spec=` first tunes with that spec (its own budget and seed, on `threads` threads) and evaluates its best point;
// `tuned=` applies a tuned file's gains.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "t3tune/control/controller_interface.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"
#include "workflows/noise_evaluation.hpp"

int main(int argc, char** argv) {
  using namespace t3tune;
  ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  int seeds = 20, threads = 2;
  std::string spec_path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "argument '%s' is not KEY=VALUE\n", arg.c_str());
      return 2;
    }
    const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
    if (key == "preset") {
      ControllerPreset p;
      if (!StringToControllerPreset(value, &p)) return 2;
      config = MakeControllerConfig(p);
    } else if (key == "target") {
      if (!StringToTrackingTarget(value, &config.tracking_target)) return 2;
    } else if (key == "normalised") {
      config.compensator_normalised = value == "1";
    } else if (key == "compensator") {
      config.parts.compensator = value == "1";
    } else if (key == "zeta") {
      config.compensator_zeta = value == "1";
    } else if (key == "seeds") {
      seeds = std::atoi(value.c_str());
    } else if (key == "threads") {
      threads = std::atoi(value.c_str());
    } else if (key == "spec") {
      spec_path = value;
    } else if (key == "tuned") {
      std::ifstream in(value);
      if (!in) {
        std::fprintf(stderr, "%s: cannot open\n", value.c_str());
        return 2;
      }
      ApplyGainsJson(nlohmann::json::parse(in), value, &config.gains);
    } else {
      config.gains.Set(key, std::atof(value.c_str()));
    }
  }
  if (!spec_path.empty()) {
    TuningSpec spec = ReadTuningSpec(spec_path);
    spec.options.num_threads = threads;
    const auto start = std::chrono::steady_clock::now();
    RolloutProblem problem(spec);
    TuneSummary tune;
    Tune(spec.options, &problem, &tune);
    config = problem.ControllerAt(tune.best.x, 0);
    std::printf("tuned %s: %d evaluations, cost %.4f -> %.4f, %.1f s\n", spec_path.c_str(), tune.evaluations,
                tune.initial_cost(), tune.best_cost(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    for (size_t i = 0; i < spec.variables.size(); ++i) {
      std::printf("  %s = %.17g\n", spec.variables[i].variable.name.c_str(), tune.best.x[i]);
    }
  }
  const NoiseEvaluation e = EvaluateMeasurementNoise({{"law", config}}, {0.0, 1e-6, 1e-4}, seeds, threads);
  std::printf("%d seeds per row, mean +- 95 %% half-width\n%s", seeds, e.FormatTable().c_str());
  return 0;
}
