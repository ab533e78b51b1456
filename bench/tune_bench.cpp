// Tuning throughput: evaluations/s and rollouts/s of the default spec (tuning/paper.yaml) on 1 and 2 threads,
// the 2-thread speed-up against the 1-thread run measured here (target >= 1.8x), a check that both give the
// same best cost to the bit, and the wall time of the whole default spec on 2 threads (target <= 60 s).
//
//   build-tune/bench/tune_bench              # everything (about a minute on a 2-core machine)
//   build-tune/bench/tune_bench --quick      # throughput only, no full run
//   build-tune/bench/tune_bench --evaluations 40 --spec tuning/robust.yaml
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace {

struct Measured {
  int threads = 0;
  int evaluations = 0;
  long long rollouts = 0;
  double seconds = 0.0;
  double best_cost = 0.0;
};

Measured RunOnce(const t3tune::TuningSpec& spec, int threads, int max_evaluations) {
  t3tune::TuneOptions options = spec.options;
  options.num_threads = threads;
  options.show_progress = false;
  if (max_evaluations > 0) options.max_evaluations = max_evaluations;
  t3tune::RolloutProblem problem(spec);
  t3tune::TuneSummary summary;
  t3tune::Tune(options, &problem, &summary);
  return {summary.num_threads, summary.evaluations, summary.rollouts, summary.session_seconds, summary.best_cost()};
}

}  // namespace

int main(int argc, char** argv) {
  std::string spec_path = std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml";
  int evaluations = 30;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--evaluations") == 0 && i + 1 < argc) {
      evaluations = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--spec") == 0 && i + 1 < argc) {
      spec_path = argv[++i];
    } else {
      std::fprintf(stderr, "usage: tune_bench [--quick] [--evaluations N] [--spec S]\n");
      return 2;
    }
  }
  const t3tune::TuningSpec spec = t3tune::ReadTuningSpec(spec_path);
  std::printf("spec %s: %zu scenarios, %zu variables, %s\n", spec_path.c_str(), spec.scenarios.size(),
              spec.variables.size(), t3tune::TuneAlgorithmToString(spec.options.algorithm));

  RunOnce(spec, 1, 2);  // warm-up: page in code and data
  const Measured one = RunOnce(spec, 1, evaluations);
  const Measured two = RunOnce(spec, 2, evaluations);
  std::printf("\n| threads | evaluations | rollouts | wall [s] | evaluations/s | rollouts/s | speed-up |\n");
  std::printf("|--------:|------------:|---------:|---------:|--------------:|-----------:|---------:|\n");
  for (const Measured& m : {one, two}) {
    std::printf("| %7d | %11d | %8lld | %8.2f | %13.2f | %10.1f | %7.2fx |\n", m.threads, m.evaluations, m.rollouts,
                m.seconds, m.evaluations / m.seconds, m.rollouts / m.seconds, one.seconds / m.seconds);
  }
  const bool same = one.best_cost == two.best_cost;
  std::printf("\nbest cost 1 thread %.17g, 2 threads %.17g: %s\n", one.best_cost, two.best_cost,
              same ? "identical" : "DIFFERENT");
  std::printf("2-thread speed-up %.2fx (target >= 1.8x)\n", one.seconds / two.seconds);

  if (!quick) {
    const Measured full = RunOnce(spec, 2, 0);
    std::printf("whole default spec (%d evaluations, %lld rollouts) on 2 threads: %.1f s (target <= 60 s), best %.6g\n",
                full.evaluations, full.rollouts, full.seconds, full.best_cost);
  }
  return same ? 0 : 1;
}
