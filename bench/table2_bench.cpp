// Wall time of the full Table 2 experiment (3 types identified from one log x 5 process + 5 measurement noise
// intensities x 20 seeds = 600 rollouts of T = 10 s, common gains) on N threads, with the same experiment on
// 1 thread as the baseline measured in this run; and the oracle row (one rollout of the oracle benchmark) beside
// one rollout of the default controller. Usage: table2_bench [threads = 2]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "t3tune/sim/rollout.hpp"
#include "workflows/oracle_benchmark.hpp"
#include "workflows/table2_experiment.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

int main(int argc, char** argv) {
  using namespace t3tune;
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const IdentLog log = ParseIdentLog(FormatCsv(ClosedLoopIdentLog(1)), "closed-loop log");
  std::printf("%-44s %10s %10s\n", "what", "threads", "wall [s]");
  for (int th : {1, threads}) {
    Table2Options o;
    o.threads = th;
    const auto start = Clock::now();
    const Table2Result r = RunTable2Experiment(log, o);
    std::printf("%-44s %10d %10.2f   (%d rollouts, identification %.2f s)\n", "Table 2 experiment, full", th,
                Since(start), r.rollouts,
                r.identifications[0].seconds + r.identifications[1].seconds + r.identifications[2].seconds);
  }
  const Scenario s;
  const int repeats = 20;
  auto t0 = Clock::now();
  double sink = 0.0;
  for (int k = 0; k < repeats; ++k) sink += RunOracle(s, OracleOptions()).metrics.tracking_rmse;
  const double oracle = Since(t0) / repeats;
  const ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  RolloutWorkspace ws(c);
  t0 = Clock::now();
  for (int k = 0; k < repeats; ++k) sink += Simulate(c, s, &ws).metrics.tracking_rmse;
  const double rollout = Since(t0) / repeats;
  std::printf("%-44s %10d %10.4f\n", "oracle row (min_norm target), one rollout", 1, oracle);
  std::printf("%-44s %10d %10.4f\n", "default controller, one rollout (baseline)", 1, rollout);
  std::printf("(checksum %.6f)\n", sink);
  return 0;
}
