// Small helpers shared by the identification sources. Private to src/ident.
#pragma once

#include <chrono>
#include <string>

namespace t3tune::ident_helpers {

using Clock = std::chrono::steady_clock;
inline double Seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

// Writes m to *why (when given) and returns false: the IsValid idiom.
inline bool Fail(std::string* why, const std::string& m) {
  if (why != nullptr) *why = m;
  return false;
}

}  // namespace t3tune::ident_helpers
