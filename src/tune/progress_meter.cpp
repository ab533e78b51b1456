#include "progress_meter.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace t3tune {

ProgressMeter::ProgressMeter(bool wanted, int total_evaluations, double max_wall_seconds)
    : enabled_(wanted && ::isatty(STDERR_FILENO) == 1), total_(total_evaluations), max_wall_(max_wall_seconds) {}

std::string FormatDuration(double seconds) {
  char buf[64];
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  if (seconds < 60.0) {
    std::snprintf(buf, sizeof(buf), "%.1f s", seconds);
  } else {
    const long s = std::lround(seconds);
    std::snprintf(buf, sizeof(buf), "%ld m %02ld s", s / 60, s % 60);
  }
  return buf;
}

void ProgressMeter::Update(int evaluations, int simulated, double best_cost, double elapsed, double session,
                           bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && printed_ && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  printed_ = true;
  // Remaining: the session's simulation rate times what is left of the budget, capped by the wall budget.
  double remaining = -1.0;
  if (simulated > 0) remaining = session / simulated * std::max(0, total_ - evaluations);
  if (max_wall_ > 0.0) remaining = remaining < 0.0 ? max_wall_ - elapsed : std::min(remaining, max_wall_ - elapsed);
  std::fprintf(stderr, "\rtune: %d/%d evaluations, best %.6g, %s elapsed, ~%s left   ", evaluations, total_,
               best_cost, FormatDuration(elapsed).c_str(), FormatDuration(remaining).c_str());
  std::fflush(stderr);
}

void ProgressMeter::Finish() {
  if (enabled_ && printed_) std::fputc('\n', stderr);
  printed_ = false;
}

}  // namespace t3tune
