// Shared pieces of the benchmark programs.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

namespace t3tune::bench {

// Console output plus a record of the fastest CPU time per benchmark function (the "min" aggregate when
// repetitions are used): robust against other load on a shared machine, and what the ratio tables print.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "min") continue;
      const std::string name = r.run_name.function_name;
      const double t = r.GetAdjustedCPUTime();
      auto it = ns_.find(name);
      if (it == ns_.end() || t < it->second) ns_[name] = t;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const std::map<std::string, double>& ns() const { return ns_; }

 private:
  std::map<std::string, double> ns_;
};

// benchmark::Initialize with defaults for a meaningful table on a shared machine: 5 repetitions, randomly
// interleaved, aggregates only (flags on the command line still override them). Returns false when an
// argument was not recognised.
inline bool InitializeWithTableDefaults(int* argc, char*** argv) {
  static char reps[] = "--benchmark_repetitions=5";
  static char interleave[] = "--benchmark_enable_random_interleaving=true";
  static char aggregates[] = "--benchmark_display_aggregates_only=true";
  static std::vector<char*> args;
  args.assign(*argv, *argv + *argc);
  args.insert(args.begin() + 1, {reps, interleave, aggregates});
  *argc = static_cast<int>(args.size());
  *argv = args.data();
  benchmark::Initialize(argc, *argv);
  return !benchmark::ReportUnrecognizedArguments(*argc, *argv);
}

}  // namespace t3tune::bench
