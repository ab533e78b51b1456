// Private to the tuner: one self-overwriting status line on stderr, at most a few times a second, and only
// when stderr is a terminal (a log file or a pipe stays clean).
#pragma once

#include <chrono>
#include <string>

namespace t3tune {

class ProgressMeter {
 public:
  // `total_evaluations` is the budget (initial evaluation included); `max_wall_seconds` 0 means none.
  ProgressMeter(bool wanted, int total_evaluations, double max_wall_seconds);
  bool enabled() const { return enabled_; }

  // `evaluations` done so far (replayed ones included), `simulated` of them in this session, `elapsed` the
  // run's wall time including previous sessions, `session` this session's.
  void Update(int evaluations, int simulated, double best_cost, double elapsed, double session, bool force);
  void Finish();  // ends the line

 private:
  bool enabled_ = false;
  bool printed_ = false;
  int total_ = 0;
  double max_wall_ = 0.0;
  std::chrono::steady_clock::time_point last_{};
};

// "1 m 05 s", "12.3 s": the human form used in progress and reports.
std::string FormatDuration(double seconds);

}  // namespace t3tune
