// Identification speed: fit a T3 FLS (2 inputs x 5 MFs, K = 3: 30 shape + 50 consequent = 80 parameters)
// to 10 000 samples of sin(x1) + 0.5 x2^2 - 0.3 x1 x2 on [-2, 2]^2 with the three Jacobians in the same run:
// analytic (FlsShapeGradient's hand-derived shape gradient + the exact regressor; the default), automatic
// (Jets seeded on the MFs each sample touches + the exact regressor) and Ceres' forward differences of the
// same residuals. Prints fit time (wall and process CPU), iterations, the RMSE on a clean 101 x 101 test
// grid, residual/Jacobian evaluation rates, and the ratios.
// Reference for scale (issue 4): scipy least_squares (trf, 2-point) ~28 s at test RMSE 0.012.
// Both problems are fitted: "varpro" (consequents projected out, Ceres over the 30 MF parameters; the
// default) and "joint" (all 80 parameters). Options as identify's defaults, function tolerance 1e-3.
//
//   build-*/bench/ident_bench [--threads N]
//
// Selection mode: wall time of SelectModel (3 types x 4 MF counts {2, 3, 4, 5} x 3 regularisations
// {1e-8, 1e-4, 1e-2} x 5 folds, equation error, `--max-iterations` per fit, default 10) on a 6 000-sample
// log of the "smooth" synthetic robot, on a committed log (`--log`, default the case study's variance-0.05
// log) and on the main job's 10 001-sample closed-loop robot log, with 1 thread and with 2 threads, the
// latter both in the table's order (baseline) and largest group first (the default), alternating in the same
// run; the candidate table's hash for each (they must be equal: same bytes). Then a 20-model bootstrap
// ensemble of the chosen candidate with 1 and 2 threads; also each candidate refitted on the whole
// synthetic log and scored against F_true on a fresh log of the same robot, beside the chosen one. The
// table hashes also compare two builds (the least squares' sparse accumulation keeps every bit).
//
//   build-*/bench/ident_bench --selection [--log datasets/case_study_var0.05.csv] [--max-iterations 10] [--quick]
// (--quick: only the 2-thread selection per log, for comparing two builds.)
//
// Selection-study mode (workflows/selection_study.hpp): on 3 synthetic robots x 5 data seeds, the chosen
// candidate's RMSE vs F_true on a fresh log over the best candidate's, and the nesting contract of every refit.
//
//   build-*/bench/ident_bench --selection-study [--experiments 120] [--max-iterations 10] [--threads 2]
//                             [--folds 5] [--repeats 1] [--small-grid] [--robot smooth]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/bootstrap_ensemble.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/gaussian_sampler.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/model_selection.hpp"
#include "t3tune/ident/ident_data.hpp"
#include "t3tune/ident/identify.hpp"
#include "workflows/selection_study.hpp"
#include "workflows/table2_experiment.hpp"

namespace {

using t3tune::FlsModel;

double Target(double a, double b) { return std::sin(a) + 0.5 * b * b - 0.3 * a * b; }

t3tune::IdentData MakeData(int count, std::uint64_t seed) {
  t3tune::GaussianSampler rng(seed);
  t3tune::IdentData d;
  d.source = "bench";
  d.input_names = {"x1", "x2"};
  for (int k = 0; k < count; ++k) {
    const double a = rng.Uniform(-2.0, 2.0), b = rng.Uniform(-2.0, 2.0);
    d.x.push_back(a);
    d.x.push_back(b);
    d.y.push_back(Target(a, b));
    d.t.push_back(1e-3 * k);
    d.validation.push_back(0);
  }
  d.z3 = d.z3_smooth = d.z2 = d.u1 = std::vector<double>(static_cast<size_t>(count), 0.0);
  d.Finalise();
  return d;
}

double TestRmse(const FlsModel& m) {
  t3tune::FlsEvaluator eval(m);
  double sq = 0.0;
  int n = 0;
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 100; ++j) {
      const double x[2] = {-2.0 + 0.04 * i, -2.0 + 0.04 * j};
      const double e = eval.Evaluate(x) - Target(x[0], x[1]);
      sq += e * e;
      ++n;
    }
  }
  return std::sqrt(sq / n);
}

struct Row {
  std::string name;
  double seconds = 0.0, cpu_seconds = 0.0, rmse = 0.0, initial_rmse = 0.0, residual_rate = 0.0, jacobian_rate = 0.0;
  int iterations = 0;
  std::string termination;
};

Row Fit(const t3tune::IdentData& d, bool projection, t3tune::IdentDerivatives derivatives, int threads) {
  t3tune::IdentifyOptions o;
  o.type = t3tune::FlsType::kT3;
  o.inputs = d.input_names;
  o.mfs = {5};
  o.derivatives = derivatives;
  o.variable_projection = projection;
  o.num_threads = threads;
  o.split.validation_every = 0;
  o.max_iterations = 100;
  o.function_tolerance = 1e-3;  // stop when an iteration improves the cost by less than 0.1 %
  t3tune::IdentifySummary s;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const FlsModel m = t3tune::FitIdentData(d, o, &s);
  Row r;
  r.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.name = std::string(projection ? "varpro" : "joint") + " " + t3tune::IdentDerivativesToString(derivatives);
  r.rmse = TestRmse(m);
  r.initial_rmse = s.initial_train_rmse;
  r.iterations = static_cast<int>(s.solver.iterations.size()) - 1;
  r.termination = ceres::TerminationTypeToString(s.solver.termination_type);
  const double samples = static_cast<double>(s.num_train);
  r.residual_rate = s.solver.num_residual_evaluations * samples / s.solver.residual_evaluation_time_in_seconds;
  r.jacobian_rate = s.solver.num_jacobian_evaluations * samples / s.solver.jacobian_evaluation_time_in_seconds;
  return r;
}

}  // namespace

double WallSeconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

std::string WithoutLastColumn(const std::string& csv) {
  std::string out;
  for (size_t begin = 0; begin < csv.size();) {
    const size_t end = csv.find('\n', begin);
    const std::string row = csv.substr(begin, end - begin);
    out += row.substr(0, row.rfind(',')) + "\n";
    begin = end + 1;
  }
  return out;
}

// FNV-1a of a text: tables of two builds (or two schedules) compared by one printed number.
unsigned long long Fnv(const std::string& text) {
  unsigned long long h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

struct TimedSelection {
  double seconds = 0.0;
  t3tune::SelectionResult result;
};

TimedSelection TimeSelection(const t3tune::IdentData& d, t3tune::SelectionOptions o, int threads, bool largest_first) {
  o.num_threads = threads;
  o.largest_first = largest_first;
  const auto start = std::chrono::steady_clock::now();
  TimedSelection t;
  t.result = t3tune::SelectModel(d, o);
  t.seconds = WallSeconds(start);
  return t;
}

int SelectionBench(const std::string& log_path, int max_iterations, bool quick) {
  using namespace t3tune;
  DatasetOptions g;
  g.num_experiments = 120;  // 120 x 0.5 s, ~50 rows each: ~6 000 samples
  g.process_noise_variance = 0.01;
  g.seed = 1;
  const IdentLog synthetic = ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot("smooth"))), "smooth robot");
  g.seed = 2;
  const IdentLog fresh_log = ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot("smooth"))), "smooth fresh");
  const IdentLog committed = ReadIdentLog(log_path);
  // The main job's robot log (10 s of the default closed loop at 1 ms: 10 001 rows), fitted in the plant frame.
  const IdentLog robot = ParseIdentLog(FormatCsv(ClosedLoopIdentLog(1)), "closed-loop robot log");
  SelectionOptions o;
  o.base.max_iterations = max_iterations;
  std::printf("ident_bench --selection: %zu types x %zu MF counts x %zu regularisations x %d folds, %d iterations per fit\n",
              o.types.size(), o.mfs.size(), o.regularisations.size(), o.folds, max_iterations);
  std::printf("  (table hash: FNV-1a of the candidate table without its seconds column)\n");
  SelectionResult chosen_on_synthetic;
  for (const IdentLog* log : {&synthetic, &committed, &robot}) {
    const IdentData d = PrepareIdentData(*log, o.base.inputs, o.base.differentiator, o.base.split);
    if (quick) {  // the 2-thread default only: a quick A/B of two builds
      const TimedSelection fast = TimeSelection(d, o, 2, true);
      std::printf("  %-26s %5d samples: 2 threads %7.2f s, table hash %016llx\n", log->source.c_str(), d.NumSamples(),
                  fast.seconds, Fnv(WithoutLastColumn(fast.result.TableCsv())));
      continue;
    }
    // 1 thread: one run (the order does not matter). 2 threads: baseline and new alternate in the same run,
    // so that both see the same machine load.
    std::vector<unsigned long long> hashes;
    const TimedSelection one = TimeSelection(d, o, 1, true);
    const TimedSelection base = TimeSelection(d, o, 2, false);
    const TimedSelection fast = TimeSelection(d, o, 2, true);
    for (const TimedSelection* t : {&one, &base, &fast}) hashes.push_back(Fnv(WithoutLastColumn(t->result.TableCsv())));
    const SelectionResult& r = fast.result;
    std::printf("  %-26s %5d samples: 1 thread %7.2f s; 2 threads: table order %7.2f s, largest first %7.2f s "
                "(%.2fx); %ld fits, chosen %s (CV RMSE %.4f), table hash %016llx\n",
                log->source.c_str(), d.NumSamples(), one.seconds, base.seconds, fast.seconds, base.seconds / fast.seconds,
                r.fits, r.candidates[static_cast<size_t>(r.chosen)].candidate.Name().c_str(),
                r.candidates[static_cast<size_t>(r.chosen)].mean_rmse, hashes.back());
    if (log == &synthetic) chosen_on_synthetic = r;
    const bool same = std::all_of(hashes.begin(), hashes.end(), [&](unsigned long long h) { return h == hashes[0]; });
    std::printf("  tables for 1 and 2 threads, both orders: %s\n", same ? "identical" : "DIFFER");
  }
  if (quick) return 0;
  // The choice on fresh data: every candidate refitted on the whole synthetic log, scored against F_true.
  const IdentData d = PrepareIdentData(synthetic, o.base.inputs, o.base.differentiator, o.base.split);
  const IdentData fresh = PrepareIdentData(fresh_log, o.base.inputs, o.base.differentiator, o.base.split);
  double best = 1e300, chosen = 0.0;
  std::string best_name;
  for (size_t i = 0; i < chosen_on_synthetic.candidates.size(); ++i) {
    IdentifySummary s;
    const SelectionCandidate& c = chosen_on_synthetic.candidates[i].candidate;
    const double rmse = TruthRmse(FitIdentData(d, CandidateOptions(o.base, c), &s), fresh);
    if (rmse < best) {
      best = rmse;
      best_name = c.Name();
    }
    if (static_cast<int>(i) == chosen_on_synthetic.chosen) chosen = rmse;
  }
  std::printf("  fresh-log RMSE vs F_true: chosen %.4f, best candidate %s %.4f (ratio %.3f)\n", chosen,
              best_name.c_str(), best, chosen / best);
  // Bootstrap of the chosen candidate.
  BootstrapOptions b;
  b.num_models = 20;
  IdentifyOptions fit = chosen_on_synthetic.chosen_options;
  fit.num_threads = 1;
  for (int threads = 1; threads <= 2; ++threads) {
    b.num_threads = threads;
    const auto start = std::chrono::steady_clock::now();
    const BootstrapResult r = BootstrapEnsemble(d, fit, b);
    std::printf("  bootstrap 20 x %s on %d samples, %d thread(s): %7.2f s wall\n",
                chosen_on_synthetic.candidates[static_cast<size_t>(chosen_on_synthetic.chosen)].candidate.Name().c_str(),
                d.NumSamples(), threads, WallSeconds(start));
  }
  return 0;
}

// The selection study (workflows/selection_study.hpp): 3 robots x 5 seeds, logs of `experiments` x 0.5 s,
// the default grid (3 types x 4 MF counts x 3 regularisations) or the test's small one (--small-grid: 2, 3
// MFs x 1e-8, 1e-2); both choice rules read off the same table (the rule decides no fit).
int SelectionStudyBench(int experiments, int max_iterations, int threads, int folds, int repeats, bool small_grid,
                        const std::string& robot) {
  using namespace t3tune;
  SelectionStudyOptions o;
  if (!robot.empty()) o.robots = {robot};
  o.num_experiments = experiments;
  o.selection.base.max_iterations = max_iterations;
  o.selection.num_threads = threads;
  o.selection.folds = folds;
  o.selection.repeats = repeats;
  if (small_grid) {
    o.selection.mfs = {2, 3};
    o.selection.regularisations = {1e-8, 1e-2};
  }
  std::printf("ident_bench --selection-study: %d experiments per log, %s grid, %d folds x %d repeats, %d iterations per "
              "fit, %d thread(s)\n",
              experiments, small_grid ? "small" : "default", folds, repeats, max_iterations, threads);
  const auto start = std::chrono::steady_clock::now();
  const SelectionRule rules[2] = {SelectionRule::kLowestMean, SelectionRule::kOneStandardError};
  double worst[2] = {0.0, 0.0}, worst_second[2] = {0.0, 0.0}, worst_all[2] = {0.0, 0.0};
  int within[2] = {0, 0}, within_all[2] = {0, 0}, n = 0;
  double worst_increase = -1.0, largest_spread = 0.0;
  int worse_stages = 0;
  for (const std::string& robot : o.robots) {
    for (std::uint64_t seed : o.seeds) {
      const SelectionStudyRow r = RunSelectionStudyOne(robot, seed, o);
      std::printf("  %s\n", r.Format().c_str());
      for (int k = 0; k < 2; ++k) {
        const int c = ChooseCandidate(r.table, rules[k], folds);
        std::printf("    %-18s %-26s vs F_true ratio %.3f, second fresh log %.3f; vs y %.3f, second %.3f\n",
                    SelectionRuleToString(rules[k]), r.table[static_cast<size_t>(c)].candidate.Name().c_str(), r.Ratio(c),
                    r.SecondRatio(c), r.TargetRatio(c), r.SecondTargetRatio(c));
        worst[k] = std::max(worst[k], r.Ratio(c));
        worst_second[k] = std::max(worst_second[k], r.SecondRatio(c));
        worst_all[k] = std::max(worst_all[k], r.TargetRatio(c));
        within[k] += r.Ratio(c) <= 1.10 ? 1 : 0;
        within_all[k] += r.TargetRatio(c) <= 1.10 ? 1 : 0;
        largest_spread = std::max(largest_spread, std::fabs(r.SecondRatio(c) / r.Ratio(c) - 1.0));
      }
      if (r.Ratio() > 1.10) {  // the table behind a miss
        for (size_t i = 0; i < r.table.size(); ++i) {
          const CandidateResult& c = r.table[i];
          std::printf("      %-26s %4d parameters: CV %.4f +- %.4f, fresh vs y %.4f, vs F_true %.4f\n",
                      c.candidate.Name().c_str(), c.num_parameters, c.mean_rmse, c.std_rmse, r.fresh_rmse[i],
                      r.truth_rmse[i]);
        }
      }
      std::fflush(stdout);
      worst_increase = std::max(worst_increase, r.worst_stage_train_increase);
      worse_stages += r.stages_worse_than_start;
      ++n;
    }
  }
  for (int k = 0; k < 2; ++k) {
    std::printf("  %-18s within 10 %% of the best candidate: %d of %d (worst ratio %.3f, on the second fresh log "
                "%.3f); vs y: %d of %d (worst %.3f)\n",
                SelectionRuleToString(rules[k]), within[k], n, worst[k], worst_second[k], within_all[k], n, worst_all[k]);
  }
  std::printf("  largest ratio change between the two fresh logs %.3f; largest stage-to-stage training increase %.3g; "
              "stages worse than their start on validation: %d; %.1f s\n",
              largest_spread, worst_increase, worse_stages, WallSeconds(start));
  return 0;
}

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--selection-study") == 0) {
      int experiments = 120, iterations = 10, threads = 2, folds = 5, repeats = 1;
      bool small_grid = false;
      std::string robot;
      for (int k = a + 1; k < argc; ++k) small_grid = small_grid || std::strcmp(argv[k], "--small-grid") == 0;
      for (int k = a + 1; k + 1 < argc; ++k) {
        if (std::strcmp(argv[k], "--folds") == 0) folds = std::atoi(argv[k + 1]);
        if (std::strcmp(argv[k], "--repeats") == 0) repeats = std::atoi(argv[k + 1]);
        if (std::strcmp(argv[k], "--robot") == 0) robot = argv[k + 1];
        if (std::strcmp(argv[k], "--experiments") == 0) experiments = std::atoi(argv[k + 1]);
        if (std::strcmp(argv[k], "--max-iterations") == 0) iterations = std::atoi(argv[k + 1]);
        if (std::strcmp(argv[k], "--threads") == 0) threads = std::atoi(argv[k + 1]);
      }
      return SelectionStudyBench(experiments, iterations, threads, folds, repeats, small_grid, robot);
    }
  }
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--selection") == 0) {
      std::string log = std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.05.csv";
      int iterations = 10;
      bool quick = false;
      for (int k = a + 1; k < argc; ++k) quick = quick || std::strcmp(argv[k], "--quick") == 0;
      for (int k = a + 1; k + 1 < argc; ++k) {
        if (std::strcmp(argv[k], "--log") == 0) log = argv[k + 1];
        if (std::strcmp(argv[k], "--max-iterations") == 0) iterations = std::atoi(argv[k + 1]);
      }
      return SelectionBench(log, iterations, quick);
    }
  }
  int threads = 1;
  for (int a = 1; a + 1 < argc; ++a) {
    if (std::strcmp(argv[a], "--threads") == 0) threads = std::atoi(argv[a + 1]);
  }
  const t3tune::IdentData d = MakeData(10000, 2024);
  std::printf("ident_bench: T3, 2 inputs x 5 MFs (80 parameters), 10000 samples, %d thread(s)\n", threads);
  std::printf("(resid/s and jac rows/s: sample residuals and Jacobian rows per second inside Ceres' evaluations)\n");
  std::printf("%-18s %9s %9s %6s %-16s %10s %13s %12s %12s\n", "problem, jacobian", "fit [s]", "cpu [s]", "iters", "termination",
              "test RMSE", "LS-start RMSE", "resid/s", "jac rows/s");
  const Row rows[6] = {Fit(d, true, t3tune::IdentDerivatives::kAnalytic, threads),
                       Fit(d, true, t3tune::IdentDerivatives::kAutomatic, threads),
                       Fit(d, true, t3tune::IdentDerivatives::kNumeric, threads),
                       Fit(d, false, t3tune::IdentDerivatives::kAnalytic, threads),
                       Fit(d, false, t3tune::IdentDerivatives::kAutomatic, threads),
                       Fit(d, false, t3tune::IdentDerivatives::kNumeric, threads)};
  for (const Row& r : rows) {
    std::printf("%-18s %9.3f %9.3f %6d %-16s %10.5f %13.5f %12.3g %12.3g\n", r.name.c_str(), r.seconds,
                r.cpu_seconds, r.iterations,
                r.termination.c_str(), r.rmse, r.initial_rmse, r.residual_rate, r.jacobian_rate);
  }
  // rows: 0-2 varpro analytic / automatic / numeric, 3-5 joint likewise.
  for (int b : {0, 3}) {
    std::printf("%s: analytic vs automatic (Jets) fit time %.1fx, Jacobian rows/s %.1fx; "
                "automatic vs numeric fit time %.1fx, Jacobian rows/s %.1fx\n",
                b == 0 ? "varpro" : "joint ", rows[b + 1].seconds / rows[b].seconds,
                rows[b].jacobian_rate / rows[b + 1].jacobian_rate, rows[b + 2].seconds / rows[b + 1].seconds,
                rows[b + 1].jacobian_rate / rows[b + 2].jacobian_rate);
  }
  std::printf("default (varpro analytic) vs joint analytic: fit time %.1fx\n", rows[3].seconds / rows[0].seconds);
  for (int k : {0, 1, 3, 4}) {
    std::printf("%-17s vs scipy least_squares (28 s, RMSE 0.012, issue 4): %3.0fx by wall time, %3.0fx by CPU time, "
                "RMSE %.4f%s\n",
                rows[k].name.c_str(), 28.0 / rows[k].seconds, 28.0 / rows[k].cpu_seconds, rows[k].rmse,
                k == 0 ? "  <- default" : "");
  }
  // Iteration counts depend on the LM path, which a different sample set changes (13 to 23 iterations
  // seen): the default on five more data sets, so that the headline is not one lucky draw.
  double worst_seconds = 0.0, worst_cpu = 0.0, worst_rmse = 0.0;
  int min_iterations = 1 << 30, max_iterations = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Row r = Fit(MakeData(10000, seed), true, t3tune::IdentDerivatives::kAnalytic, threads);
    worst_seconds = std::max(worst_seconds, r.seconds);
    worst_cpu = std::max(worst_cpu, r.cpu_seconds);
    worst_rmse = std::max(worst_rmse, r.rmse);
    min_iterations = std::min(min_iterations, r.iterations);
    max_iterations = std::max(max_iterations, r.iterations);
  }
  std::printf("default on 5 other data seeds: slowest %.3f s wall (%.0fx), %.3f s CPU, %d-%d iterations, worst test "
              "RMSE %.5f\n",
              worst_seconds, 28.0 / worst_seconds, worst_cpu, min_iterations, max_iterations, worst_rmse);
  std::printf("(wall time is only meaningful on an otherwise idle machine; CPU time is the process's, all threads)\n");
  return 0;
}
