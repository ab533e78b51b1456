// Is the single-point evaluator bound by latency or by throughput? ns per evaluation on the issue-2 grid
// (fls_bench_grid.hpp, 2 inputs) for independent points (what fls_bench times) and for a dependent chain
// (each point's first input depends on the previous y, so evaluations cannot overlap). Equal numbers mean
// the kernel's dependency chain, not its instruction count, sets the time. Best of 15 passes over the points.
//
//   build/bench/fls_latency_bench                 # the table
//   valgrind --tool=callgrind --callgrind-out-file=/dev/null build/bench/fls_latency_bench --count t3
//                                                 # exactly 40 960 evaluations, no timing: instructions per
//                                                 # evaluation = "Collected" / 40 960 (set-up included, < 1 %)
// --count takes t1, t3, t1r or t3r (r: with the regressor).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fls_bench_grid.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"

namespace t3tune::bench {
namespace {

constexpr int kPasses = 10;  // of kNumPoints points: 40 960 evaluations

struct Case {
  const char* name;
  FlsType type;
  bool regressor;
};
constexpr Case kCases[] = {{"t1", FlsType::kT1, false}, {"t1r", FlsType::kT1, true},
                           {"t3", FlsType::kT3, false}, {"t3r", FlsType::kT3, true}};

// One pass over the points; dependent: x1 of each point is perturbed by 1e-300 * (previous y), which
// changes nothing numerically but makes every evaluation wait for the one before.
double Pass(FlsEvaluator* eval, FlsRegressor<double>* reg, const std::vector<double>& points, bool dependent) {
  double sum = 0.0, y = 0.0;
  for (int k = 0; k < kNumPoints; ++k) {
    double x[2] = {points[2 * static_cast<size_t>(k)], points[2 * static_cast<size_t>(k) + 1]};
    if (dependent) x[0] += 1e-300 * y;
    y = reg != nullptr ? eval->Evaluate(x, reg) + reg->upper[0] : eval->Evaluate(x);
    sum += y;
  }
  return sum;
}

double BestNs(FlsEvaluator* eval, FlsRegressor<double>* reg, const std::vector<double>& points, bool dependent,
              double* checksum) {
  double best = 1e300;
  for (int rep = 0; rep < 15; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int p = 0; p < kPasses; ++p) *checksum += Pass(eval, reg, points, dependent);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, ns / (kPasses * kNumPoints));
  }
  return best;
}

int Main(int argc, char** argv) {
  const std::vector<double> points = BenchPoints(2);
  if (argc == 3 && std::strcmp(argv[1], "--count") == 0) {
    for (const Case& c : kCases) {
      if (c.name != std::string(argv[2])) continue;
      FlsEvaluator eval(BenchModel(c.type, 2));
      FlsRegressor<double> reg(eval.layout());
      double sum = 0.0;
      for (int p = 0; p < kPasses; ++p) sum += Pass(&eval, c.regressor ? &reg : nullptr, points, false);
      std::printf("%d evaluations of %s, checksum %.17g\n", kPasses * kNumPoints, c.name, sum);
      return 0;
    }
  }
  if (argc != 1) {
    std::fprintf(stderr, "usage: %s [--count t1|t1r|t3|t3r]\n", argv[0]);
    return 2;
  }
  std::printf("fls_latency_bench: 2 inputs x 5 MFs, %d points, best of 15 passes of %d\n", kNumPoints, kPasses);
  std::printf("case   independent [ns]   dependent [ns]   dependent / independent\n");
  double checksum = 0.0;
  for (const Case& c : kCases) {
    FlsEvaluator eval(BenchModel(c.type, 2));
    FlsRegressor<double> reg(eval.layout());
    FlsRegressor<double>* r = c.regressor ? &reg : nullptr;
    const double ind = BestNs(&eval, r, points, false, &checksum);
    const double dep = BestNs(&eval, r, points, true, &checksum);
    std::printf("%-4s   %16.1f   %14.1f   %23.2f\n", c.name, ind, dep, dep / ind);
  }
  std::printf("(checksum %.6g)\n", checksum);
  return 0;
}

}  // namespace
}  // namespace t3tune::bench

int main(int argc, char** argv) { return t3tune::bench::Main(argc, argv); }
