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

}  // namespace t3tune::bench
