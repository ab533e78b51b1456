// The controller sensitivity table (workflows/controller_sensitivity.hpp): default vs hold_manifold over Ts,
// e(0), the plant and the MF count, on paired seeds. Usage: controller_sensitivity_bench [seeds = 20] [threads = 2]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "workflows/controller_sensitivity.hpp"

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const auto start = std::chrono::steady_clock::now();
  const t3tune::ControllerSensitivity r = t3tune::RunControllerSensitivity(seeds, threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s%d seeds per cell, %.1f s on %d threads\n", r.FormatTable().c_str(), seeds, seconds, threads);
  return 0;
}
