// Per-evaluation cost of the tuning checkpoint when the run already holds N evaluations: appending the new
// record (CheckpointAppender: what the tuner does, one line written and synced) against rewriting the whole
// checkpoint (WriteCheckpoint: what every checkpoint cost when the file was rewritten; the baseline, measured in
// the same run). Records have the shape of tuning/paper.yaml's: 3 variables, 4 scenarios of 5 terms each.
// The claim: the append's cost at N = 1000 is within noise of its cost at N = 10 (ratio ~1), while the
// rewrite's grows with N.
//
//   build/bench/checkpoint_bench            # min of 5 runs per cell
//   build/bench/checkpoint_bench 9          # min of 9
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "t3tune/tune/tune_checkpoint.hpp"

namespace t3tune {
namespace {

EvaluationRecord ShapedRecord(int start, int index) {
  EvaluationRecord r;
  r.start = start;
  r.index_in_start = index;
  r.u = {0.123456789012345, 0.5 + 1e-3 * index, 0.987654321098765};
  r.x = {1.23456789012345, 0.25 + 1e-3 * index, 9.87654321098765};
  for (int s = 0; s < 4; ++s) {
    ScenarioOutcome o;
    o.cost = 1.0 / (3.0 + s + index);
    o.progress = 1.0;
    o.terms = {0.1 * s, 0.2, 1.0 / 7.0, 2.0 / 3.0, 1e-5 * index};
    r.outcomes.push_back(o);
    r.scenario_costs.push_back(o.cost);
  }
  r.cost = r.scenario_costs[0];
  return r;
}

TuneCheckpoint ShapedCheckpoint(int n) {
  TuneCheckpoint c;
  nlohmann::json vars = nlohmann::json::array();
  for (const char* name : {"q0", "eta", "mu"}) vars.push_back({{"name", name}, {"lower", 0.0}, {"upper", 10.0}});
  c.identity = {{"variables", vars}, {"num_scenarios", 4}, {"num_starts", 1}};
  c.has_initial = true;
  c.initial = ShapedRecord(-1, 0);
  c.starts.resize(1);
  for (int k = 0; k < n; ++k) c.starts[0].push_back(ShapedRecord(0, k));
  return c;
}

template <typename F>
double MinSeconds(int repeats, F&& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

struct Cost {
  double append = 0.0, rewrite = 0.0;  // seconds per evaluation
};

Cost Measure(const std::string& path, int n, int repeats) {
  constexpr int kAppends = 100;  // evaluations checkpointed per timed run
  Cost c;
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    WriteCheckpoint(path, ShapedCheckpoint(n));  // a run that holds n evaluations
    CheckpointAppender appender;
    appender.Continue(path, ReadCheckpoint(path));
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kAppends; ++k) {
      appender.Add(ShapedRecord(0, n + k), 1.0);
      appender.Flush(1.0, false);
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / kAppends);
  }
  c.append = best;
  const TuneCheckpoint whole = ShapedCheckpoint(n);
  c.rewrite = MinSeconds(repeats, [&] {
                for (int k = 0; k < 10; ++k) WriteCheckpoint(path, whole);
              }) / 10.0;
  return c;
}

}  // namespace
}  // namespace t3tune

int main(int argc, char** argv) {
  using namespace t3tune;
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("t3tune_checkpoint_bench_" + std::to_string(::getpid()) + ".jsonl"))
          .string();
  const Cost at10 = Measure(path, 10, repeats);
  const Cost at1000 = Measure(path, 1000, repeats);
  std::filesystem::remove(path);
  std::printf("checkpoint_bench: per-evaluation checkpoint cost, min of %d runs, file in %s\n", repeats,
              std::filesystem::temp_directory_path().c_str());
  std::printf("  %-28s %14s %14s %14s\n", "", "N = 10 [us]", "N = 1000 [us]", "1000 / 10");
  std::printf("  %-28s %14.1f %14.1f %14.2f\n", "append (the tuner)", 1e6 * at10.append, 1e6 * at1000.append,
              at1000.append / at10.append);
  std::printf("  %-28s %14.1f %14.1f %14.2f\n", "rewrite (baseline)", 1e6 * at10.rewrite, 1e6 * at1000.rewrite,
              at1000.rewrite / at10.rewrite);
  return 0;
}
