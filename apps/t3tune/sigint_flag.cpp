#include "sigint_flag.hpp"

#include <csignal>

namespace t3tune::app {
namespace {

// Lock-free, so setting it from the signal handler is safe.
std::atomic<bool> g_interrupted{false};

extern "C" void OnSigint(int) {
  g_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program at once
}

}  // namespace

SigintFlag::SigintFlag() {
  g_interrupted = false;
  previous_ = std::signal(SIGINT, OnSigint);
}

SigintFlag::~SigintFlag() { std::signal(SIGINT, previous_); }

const std::atomic<bool>* SigintFlag::get() const { return &g_interrupted; }

}  // namespace t3tune::app
