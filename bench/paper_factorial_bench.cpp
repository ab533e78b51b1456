// The paper preset's divergence as a 2^5 factorial (workflows/paper_factorial.hpp) on the case study: prints the
// table and the diverged runs per factor level, writes DIR/paper_factorial.csv and DIR/paper_factorial.png.
// Usage: paper_factorial_bench [DIR = runs/paper_factorial] [threads = 2]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "t3tune/core/csv_table.hpp"
#include "workflows/figure.hpp"
#include "workflows/paper_factorial.hpp"

int main(int argc, char** argv) {
  using namespace t3tune;
  const std::string dir = argc > 1 ? argv[1] : "runs/paper_factorial";
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const auto start = std::chrono::steady_clock::now();
  const PaperFactorialResult r = RunPaperFactorial(Scenario(), threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s32 rollouts in %.2f s on %d threads\n", r.FormatTable().c_str(), seconds, threads);
  WriteCsvAtomic(dir + "/paper_factorial.csv", r.ToCsv());
  if (GnuplotAvailable()) PlotPaperFactorial(r, dir + "/paper_factorial.png");
  std::printf("written %s/paper_factorial.csv and .png\n", dir.c_str());
  return 0;
}
