// Ctrl-C for the long commands: while a SigintFlag lives, the first SIGINT sets its flag instead of ending
// the program (a second one ends it at once, as usual). `tune` polls the flag and stops cleanly keeping the
// best; `identify` passes it as its cancel flag, and the Cancelled it then throws reaches main(), which prints
// one line and exits with kExitInterrupted, nothing written.
#pragma once

#include <atomic>

namespace t3tune::app {

constexpr int kExitInterrupted = 130;  // the shell's convention for "ended by SIGINT"

class SigintFlag {
 public:
  SigintFlag();   // clears the flag and installs the handler
  ~SigintFlag();  // restores the previous handler
  SigintFlag(const SigintFlag&) = delete;
  SigintFlag& operator=(const SigintFlag&) = delete;

  const std::atomic<bool>* get() const;

 private:
  void (*previous_)(int);
};

}  // namespace t3tune::app
