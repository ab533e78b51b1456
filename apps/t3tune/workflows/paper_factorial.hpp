// The paper preset's divergence, taken apart: a full 2^5 factorial over the five choices the literal composition
// makes, each factor at the paper's level (0) or an alternative (1), on one scenario (the case study by default):
//   zeta          the zeta' term of paper (54) in the compensator       0: on        1: off
//   optimal       the optimal part's inputs                             0: u1 only   1: both
//   delta         delta of kappa = sigma1 + delta sig(sigma1')^(s/m)    0: 0.001     1: 1
//   anti_windup   freeze the compensator integrator when saturated      0: off       1: on
//   s_over_m      the exponent s/m                                      0: 2         1: 5/3
// Every other setting is the `paper` preset's.
//
//   PaperFactorialResult r = RunPaperFactorial(Scenario(), 2);
//   std::puts(r.FormatTable().c_str());      // 32 runs, then per factor: diverged runs at level 0 / level 1
#pragma once

#include <string>
#include <vector>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/sim/scenario.hpp"

namespace t3tune {

constexpr int kPaperFactors = 5;
extern const char* const kPaperFactorNames[kPaperFactors];  // "zeta", "optimal", "delta", "anti_windup", "s_over_m"

// The paper preset with the factors at `levels` (bit f of `levels` = level of factor f).
ControllerConfig PaperFactorialConfig(int levels);

struct PaperFactorialRun {
  int levels = 0;
  bool diverged = false;
  double diverged_time = 0.0;  // T when it did not diverge
  double tracking_rmse = 0.0, saturated_fraction = 0.0, total_variation = 0.0;
  std::vector<double> t, error_norm;  // |e| every 10 ms up to the end of the run (for the plot)
};

struct PaperFactorialResult {
  std::vector<PaperFactorialRun> runs;  // 32, in `levels` order
  int Diverged() const;
  int DivergedAt(int factor, int level) const;  // over the 16 runs with that factor at that level
  std::string FormatTable() const;
  CsvTable ToCsv() const;
};

PaperFactorialResult RunPaperFactorial(const Scenario& scenario, int threads);

// |e(t)| of every run, log scale, one PNG (needs gnuplot).
void PlotPaperFactorial(const PaperFactorialResult& r, const std::string& path);

}  // namespace t3tune
