// Tuning throughput: evaluations/s and rollouts/s of the default spec (tuning/paper.yaml) on 1 and 2 threads,
// the 2-thread speed-up against the 1-thread run measured here (target >= 1.8x), a check that both give the
// same best cost to the bit, and the wall time of the whole default spec on 2 threads (target <= 60 s).
// Each thread count runs `--repeat` times, alternating 1, 2, 1, 2, ...; the table keeps the fastest run of each
// (the least disturbed by other processes on a shared machine) and also shows the slowest.
//
//   build-tune/bench/tune_bench              # everything (about a minute on a 2-core machine)
//   build-tune/bench/tune_bench --quick      # throughput only, no full run
//   build-tune/bench/tune_bench --evaluations 40 --repeat 5 --spec tuning/robust.yaml
#include <algorithm>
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
  int evaluations = 40;
  int repeat = 3;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--evaluations") == 0 && i + 1 < argc) {
      evaluations = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--spec") == 0 && i + 1 < argc) {
      spec_path = argv[++i];
    } else {
      std::fprintf(stderr, "usage: tune_bench [--quick] [--evaluations N] [--repeat R] [--spec S]\n");
      return 2;
    }
  }
  const t3tune::TuningSpec spec = t3tune::ReadTuningSpec(spec_path);
  std::printf("spec %s: %zu scenarios, %zu variables, %s\n", spec_path.c_str(), spec.scenarios.size(),
              spec.variables.size(), t3tune::TuneAlgorithmToString(spec.options.algorithm));

  RunOnce(spec, 1, 2);  // warm-up: page in code and data
  Measured best[2], worst[2];
  for (int r = 0; r < repeat; ++r) {
    for (int k = 0; k < 2; ++k) {
      const Measured m = RunOnce(spec, k + 1, evaluations);
      if (r == 0 || m.seconds < best[k].seconds) best[k] = m;
      if (r == 0 || m.seconds > worst[k].seconds) worst[k] = m;
      if (m.best_cost != best[0].best_cost) std::printf("warning: best cost differs between runs\n");
    }
  }
  const Measured& one = best[0];
  const Measured& two = best[1];
  std::printf("\n| threads | evaluations | rollouts | wall [s] (fastest of %d) | slowest [s] | evaluations/s | rollouts/s |"
              " speed-up |\n",
              repeat);
  std::printf("|--------:|------------:|---------:|------------------------:|------------:|--------------:|-----------:|"
              "---------:|\n");
  for (int k = 0; k < 2; ++k) {
    const Measured& m = best[k];
    std::printf("| %7d | %11d | %8lld | %23.2f | %11.2f | %13.2f | %10.1f | %7.2fx |\n", m.threads, m.evaluations,
                m.rollouts, m.seconds, worst[k].seconds, m.evaluations / m.seconds, m.rollouts / m.seconds,
                one.seconds / m.seconds);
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
