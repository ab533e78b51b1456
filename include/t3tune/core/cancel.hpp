// Cooperative cancellation of long calls (identification, simulation): the caller owns a flag, passes its
// address in the call's options and sets it (from a SIGINT handler, or the Python module on Ctrl-C); the call
// polls it at coarse points (an optimiser iteration, a fold, a control period) and throws Cancelled once it is
// set. The flag is only read, so a call that is not cancelled computes exactly what it computes without one.
// Cancelled is not an InputError: the input was fine, the caller asked to stop; nothing is written.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace t3tune {

class Cancelled : public std::runtime_error {
 public:
  explicit Cancelled(const std::string& what) : std::runtime_error(what + ": cancelled") {}
};

// A null flag never cancels.
inline bool IsCancelled(const std::atomic<bool>* flag) {
  return flag != nullptr && flag->load(std::memory_order_relaxed);
}

inline void ThrowIfCancelled(const std::atomic<bool>* flag, const char* what) {
  if (IsCancelled(flag)) throw Cancelled(what);
}

}  // namespace t3tune
