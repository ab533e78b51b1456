// The tuning engine on analytic problems with known minima (no simulator involved).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/tune/scenario_executor.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"
#include "t3tune/tune/tune_outputs.hpp"
#include "t3tune/tune/tuner.hpp"
#include "tune_test_problems.hpp"

namespace t3tune {
namespace {

using testing::DivergingBowl;
using testing::QuadraticEnsemble;
using testing::RosenbrockEnsemble;

// a in [-5, 5] from 3; b in [0.01, 100] on a log scale from 10. The scenario centres of (a, log10 b) are
// (0, -1), (1, 0), (2, 0.5), (-1, -0.3): the mean cost is minimal at a = 0.5, log10 b = -0.2, where it is the
// sum of the population variances 1.25 + 0.295 = 1.545. At the initial point it is 7.5 + 1.735 = 9.235.
std::vector<TuningVariable> QuadraticVariables() {
  return {{"a", -5.0, 5.0, 3.0, false}, {"b", 0.01, 100.0, 10.0, true}};
}
std::vector<std::vector<double>> QuadraticCentres() { return {{0.0, -1.0}, {1.0, 0.0}, {2.0, 0.5}, {-1.0, -0.3}}; }
QuadraticEnsemble MakeQuadratic() { return QuadraticEnsemble(QuadraticVariables(), QuadraticCentres()); }

std::string TempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("t3tune_tuner_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TuneOptions Quiet() {
  TuneOptions o;
  o.show_progress = false;
  return o;
}

void ExpectSameHistory(const TuneSummary& a, const TuneSummary& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  for (size_t i = 0; i < a.history.size(); ++i) {
    const EvaluationRecord& x = a.history[i];
    const EvaluationRecord& y = b.history[i];
    ASSERT_EQ(x.start, y.start) << "evaluation " << i;
    ASSERT_EQ(x.index_in_start, y.index_in_start) << "evaluation " << i;
    ASSERT_EQ(x.u, y.u) << "evaluation " << i;
    ASSERT_EQ(x.x, y.x) << "evaluation " << i;
    ASSERT_EQ(x.scenario_costs, y.scenario_costs) << "evaluation " << i;
    ASSERT_EQ(x.cost, y.cost) << "evaluation " << i;  // exact: bit-identical doubles
  }
  EXPECT_EQ(a.best.x, b.best.x);
  EXPECT_EQ(a.best.cost, b.best.cost);
  EXPECT_EQ(a.termination, b.termination);
  ASSERT_EQ(a.starts.size(), b.starts.size());
  for (size_t k = 0; k < a.starts.size(); ++k) {
    EXPECT_EQ(a.starts[k].nlopt_result, b.starts[k].nlopt_result) << "start " << k;
    EXPECT_EQ(a.starts[k].evaluations, b.starts[k].evaluations) << "start " << k;
  }
}

TEST(Tuner, BobyqaFindsTheAnalyticMinimumOfTheEnsembleMean) {
  QuadraticEnsemble p = MakeQuadratic();
  TuneOptions o = Quiet();
  o.max_evaluations = 200;
  TuneSummary s;
  Tune(o, &p, &s);
  EXPECT_NEAR(s.initial_cost(), 9.235, 1e-12);
  EXPECT_NEAR(s.best_cost(), 1.545, 1e-9);
  EXPECT_NEAR(s.best.x[0], 0.5, 1e-4);
  EXPECT_NEAR(std::log10(s.best.x[1]), -0.2, 1e-4);
  EXPECT_EQ(s.history.front().start, -1);  // evaluation 0 is the initial point
  EXPECT_EQ(s.history.front().x, (std::vector<double>{3.0, 10.0}));
  EXPECT_EQ(s.evaluations, static_cast<int>(s.history.size()));
  EXPECT_LE(s.evaluations, 201);
  EXPECT_EQ(s.rollouts, 4LL * s.evaluations);
  EXPECT_EQ(p.workspace_violations.load(), 0);
  EXPECT_TRUE(s.termination == TuneTermination::kConverged || s.termination == TuneTermination::kMaxEvaluations);
  ASSERT_EQ(s.best.outcomes.size(), 4u);
  EXPECT_EQ(s.best.outcomes[0].terms.size(), 1u);
  EXPECT_NE(s.BriefReport().find("BOBYQA"), std::string::npos);
  EXPECT_EQ(s.BriefReport().find('\n'), std::string::npos);
}

TEST(Tuner, QuantileOneIsTheMinimaxPoint) {
  // max_s (a - c_s)^2 + b^2 over centres a = 0, 1, 4: minimal at a = 2, b = 0, value 4 (the mean would give 5/3).
  QuadraticEnsemble p({{"a", -5.0, 5.0, 0.5, false}, {"b", -1.0, 1.0, 0.7, false}}, {{0, 0}, {1, 0}, {4, 0}});
  TuneOptions o = Quiet();
  o.algorithm = TuneAlgorithm::kSbplx;
  o.aggregate = TuneAggregate::kQuantile;
  o.quantile = 1.0;
  o.max_evaluations = 600;
  TuneSummary s;
  Tune(o, &p, &s);
  EXPECT_NEAR(s.best.x[0], 2.0, 1e-4);
  EXPECT_NEAR(s.best.x[1], 0.0, 1e-3);
  EXPECT_NEAR(s.best_cost(), 4.0, 1e-5);
}

TEST(Tuner, EveryAlgorithmImprovesRosenbrock) {
  // Initial point (-1.2, 1): mean of the two squares = (2.2^2 + 100 * 0.44^2) / 2 = 12.1.
  for (TuneAlgorithm a : {TuneAlgorithm::kBobyqa, TuneAlgorithm::kSbplx, TuneAlgorithm::kCobyla,
                          TuneAlgorithm::kNelderMead, TuneAlgorithm::kCrs2, TuneAlgorithm::kIsres,
                          TuneAlgorithm::kDirect, TuneAlgorithm::kEsch}) {
    RosenbrockEnsemble p;
    TuneOptions o = Quiet();
    o.algorithm = a;
    o.max_evaluations = 400;
    o.seed = 3;
    TuneSummary s;
    Tune(o, &p, &s);
    EXPECT_NEAR(s.initial_cost(), 12.1, 1e-12);
    EXPECT_LE(s.evaluations, 401) << TuneAlgorithmToString(a);
    // Quadratic-model and simplex methods reach the bottom of the valley; COBYLA's linear models and the global
    // methods (which spend most of 400 evaluations exploring) get within 1 % of the initial cost.
    const bool precise = a == TuneAlgorithm::kBobyqa || a == TuneAlgorithm::kSbplx || a == TuneAlgorithm::kNelderMead;
    EXPECT_LT(s.best_cost(), (precise ? 1e-6 : 1e-2) * s.initial_cost()) << TuneAlgorithmToString(a);
  }
}

TEST(Tuner, ThreadCountDoesNotChangeOneBit) {
  for (TuneAlgorithm a : {TuneAlgorithm::kCrs2, TuneAlgorithm::kBobyqa}) {
    TuneSummary one, two;
    for (int threads : {1, 2}) {
      QuadraticEnsemble p = MakeQuadratic();
      p.spin_microseconds = 100;  // thread 1 is slower: completion order differs from submission order
      TuneOptions o = Quiet();
      o.algorithm = a;
      o.num_starts = 3;
      o.max_evaluations = 90;
      o.num_threads = threads;
      o.seed = 11;
      Tune(o, &p, threads == 1 ? &one : &two);
      EXPECT_EQ(p.workspace_violations.load(), 0);
      EXPECT_EQ(p.prepared_threads, threads);
      EXPECT_EQ(p.max_thread_seen.load(), threads - 1) << "the second thread never ran a rollout";
    }
    ExpectSameHistory(one, two);
    EXPECT_EQ(two.num_threads, 2);
    EXPECT_EQ(one.starts.size(), 3u);
  }
}

// Like the MPI executor: one candidate at a time (so the starts run one after the other), the scenarios in
// another order than submitted; the tuner must write the same history as with its own threads.
class ReversedSerialExecutor : public ScenarioExecutor {
 public:
  int NumThreads() const override { return 2; }  // the tuner's team: 2 threads that could run starts at once
  void Prepare(TuningProblem* problem) override {
    problem_ = problem;
    problem_->PrepareThreads(2);
  }
  bool Evaluate(const std::vector<double>& x, std::vector<ScenarioOutcome>* outcomes,
                const std::function<bool()>& stop) override {
    if (busy_.exchange(true)) overlapping_calls.fetch_add(1);
    outcomes->assign(static_cast<size_t>(problem_->NumScenarios()), ScenarioOutcome{});
    for (int s = problem_->NumScenarios(); s-- > 0;) {
      if (stop()) {
        busy_ = false;
        return false;
      }
      (*outcomes)[static_cast<size_t>(s)] = problem_->EvaluateScenario(x, s, 0);
    }
    ++evaluations;
    busy_ = false;
    return true;
  }
  bool AllowsConcurrentEvaluations() const override { return false; }
  ExecutorStats Stats() const override {
    ExecutorStats st;
    st.evaluations = evaluations;
    return st;
  }
  std::atomic<int> overlapping_calls{0};
  long long evaluations = 0;

 private:
  TuningProblem* problem_ = nullptr;
  std::atomic<bool> busy_{false};
};

TEST(Tuner, AnExecutorTakingOneCandidateAtATimeGivesTheSameHistory) {
  for (TuneAlgorithm a : {TuneAlgorithm::kCrs2, TuneAlgorithm::kBobyqa}) {
    TuneSummary threads, serial;
    QuadraticEnsemble p = MakeQuadratic();
    TuneOptions o = Quiet();
    o.algorithm = a;
    o.num_starts = 3;
    o.max_evaluations = 90;
    o.num_threads = 2;
    o.seed = 11;
    Tune(o, &p, &threads);
    QuadraticEnsemble q = MakeQuadratic();
    ReversedSerialExecutor executor;
    o.executor = &executor;
    Tune(o, &q, &serial);
    ExpectSameHistory(threads, serial);
    EXPECT_EQ(executor.overlapping_calls.load(), 0) << "two starts evaluated at once";
    EXPECT_EQ(q.workspace_violations.load(), 0);
    EXPECT_EQ(executor.evaluations, serial.evaluations);
    EXPECT_EQ(serial.executor.evaluations, serial.evaluations);
    EXPECT_EQ(serial.num_threads, 2);
  }
}

TEST(Tuner, MultiStartUsesTheSeededDesignAndSplitsTheBudget) {
  QuadraticEnsemble p = MakeQuadratic();
  TuneOptions o = Quiet();
  o.algorithm = TuneAlgorithm::kCrs2;  // runs to maxeval, so the split is visible
  o.num_starts = 3;
  o.max_evaluations = 100;
  TuneSummary s;
  Tune(o, &p, &s);
  ASSERT_EQ(s.starts.size(), 3u);
  EXPECT_EQ(s.starts[0].start_x, (std::vector<double>{3.0, 10.0}));
  EXPECT_NE(s.starts[1].start_x, s.starts[2].start_x);
  EXPECT_EQ(s.starts[0].evaluations, 34);  // 100 = 34 + 33 + 33
  EXPECT_EQ(s.starts[1].evaluations, 33);
  EXPECT_EQ(s.starts[2].evaluations, 33);
  EXPECT_EQ(s.starts[0].nlopt_result, "MAXEVAL_REACHED");
  EXPECT_EQ(s.termination, TuneTermination::kMaxEvaluations);
  // History order: initial, then start 0, 1, 2, each in its own evaluation order.
  int expected_start = -1, expected_index = 0;
  for (const EvaluationRecord& r : s.history) {
    if (r.start != expected_start) {
      EXPECT_EQ(r.start, expected_start + 1);
      expected_start = r.start;
      expected_index = 0;
    }
    EXPECT_EQ(r.index_in_start, expected_index++);
  }
  // The best is the lowest cost of the history, the earliest on ties.
  for (const EvaluationRecord& r : s.history) EXPECT_GE(r.cost, s.best_cost());
}

TEST(Tuner, DivergedCandidatesArePricedFinitelyAndAvoided) {
  DivergingBowl p;
  TuneOptions o = Quiet();
  o.max_evaluations = 120;
  o.divergence_penalty = 1e3;
  TuneSummary s;
  Tune(o, &p, &s);
  // At x = 3.5 scenario 0 diverges with progress 0.25, scenarios 1 and 2 return NaN and inf.
  EXPECT_EQ(s.initial.num_diverged, 3);
  EXPECT_EQ(s.initial.scenario_costs, (std::vector<double>{1875.0, 2000.0, 2000.0}));
  EXPECT_DOUBLE_EQ(s.initial_cost(), (1875.0 + 2000.0 + 2000.0) / 3.0);
  bool saw_divergence_later = false;
  for (const EvaluationRecord& r : s.history) {
    ASSERT_TRUE(std::isfinite(r.cost));
    saw_divergence_later = saw_divergence_later || (r.start >= 0 && r.num_diverged > 0);
  }
  EXPECT_TRUE(saw_divergence_later);
  EXPECT_EQ(s.best.num_diverged, 0);
  EXPECT_LE(s.best.x[0], 2.0);
  EXPECT_NEAR(s.best_cost(), 1.0, 1e-6);  // mean of 0, 1, 2 at (1, 1)
}

TEST(Tuner, WallTimeBudgetStopsTheRun) {
  QuadraticEnsemble p = MakeQuadratic();
  p.spin_microseconds = 2000;  // 8 ms per candidate
  TuneOptions o = Quiet();
  o.algorithm = TuneAlgorithm::kCrs2;
  o.max_evaluations = 100000;
  o.max_wall_seconds = 0.3;
  TuneSummary s;
  Tune(o, &p, &s);
  EXPECT_EQ(s.termination, TuneTermination::kMaxWallTime);
  EXPECT_GE(s.wall_seconds, 0.3);
  EXPECT_LT(s.evaluations, 100);
  EXPECT_GT(s.evaluations, 1);
}

// The progress hook (what the Python module's callback is fed): one event per recorded evaluation, counted
// 1, 2, ... in recording order, with the cost just recorded and the running minimum, ending at the summary's.
TEST(Tuner, ProgressHookSeesEveryEvaluationWithTheRunningBest) {
  for (int threads : {1, 2}) {
    QuadraticEnsemble p = MakeQuadratic();
    TuneOptions o = Quiet();
    o.num_starts = 2;
    o.max_evaluations = 40;
    o.num_threads = threads;
    std::vector<TuneProgress> events;  // appended under the tuner's lock
    o.on_progress = [&events](const TuneProgress& e) { events.push_back(e); };
    TuneSummary s;
    Tune(o, &p, &s);
    ASSERT_EQ(events.size(), s.history.size());
    double best = events[0].cost;
    for (size_t k = 0; k < events.size(); ++k) {
      EXPECT_EQ(events[k].evaluations, static_cast<int>(k) + 1);
      EXPECT_EQ(events[k].budget, 41);
      best = std::min(best, events[k].cost);
      EXPECT_EQ(events[k].best_cost, best) << "event " << k;
      EXPECT_GE(events[k].elapsed_seconds, k > 0 ? events[k - 1].elapsed_seconds : 0.0);
    }
    EXPECT_EQ(events[0].cost, s.initial_cost());  // evaluation 0 is recorded first
    EXPECT_EQ(events.back().best_cost, s.best_cost());
  }
}

TEST(Tuner, InterruptedThenResumedEqualsUninterrupted) {
  for (int threads : {1, 2}) {
    const std::string ck = TempPath("resume_" + std::to_string(threads) + ".json");
    std::remove(ck.c_str());
    TuneOptions o = Quiet();
    o.algorithm = TuneAlgorithm::kCrs2;  // stochastic: the replay must also reproduce NLopt's RNG stream
    o.num_starts = 2;
    o.max_evaluations = 120;
    o.num_threads = threads;
    o.checkpoint_path = ck;  // written at the end of every session, interrupted or not
    const std::string history = TempPath("resume_" + std::to_string(threads) + ".csv");
    o.history_path = history;  // streamed: each session's file must be what its summary says, row for row
    const auto expect_streamed_history = [&](const TuneSummary& s, const char* session) {
      EXPECT_EQ(s.history_path, history);
      EXPECT_EQ(ReadFileToString(history), FormatCsv(TuneHistoryTable(s))) << session << ", " << threads << " thread(s)";
    };

    QuadraticEnsemble ref_problem = MakeQuadratic();
    TuneSummary reference;
    Tune(o, &ref_problem, &reference);
    expect_streamed_history(reference, "reference");
    std::remove(ck.c_str());

    // Two interruptions (after 100 and after 300 rollouts), then a final resume.
    std::atomic<bool> stop{false};
    TuneSummary first, second, last;
    QuadraticEnsemble p1 = MakeQuadratic();
    p1.stop_flag = &stop;
    p1.stop_after_calls = 100;
    o.stop_flag = &stop;
    Tune(o, &p1, &first);
    expect_streamed_history(first, "first");
    EXPECT_EQ(first.termination, TuneTermination::kInterrupted);
    EXPECT_LT(first.evaluations, reference.evaluations);
    ASSERT_TRUE(std::filesystem::exists(ck));

    stop = false;
    o.resume = true;
    QuadraticEnsemble p2 = MakeQuadratic();
    p2.stop_flag = &stop;
    p2.stop_after_calls = 200;
    Tune(o, &p2, &second);
    expect_streamed_history(second, "second");
    EXPECT_EQ(second.termination, TuneTermination::kInterrupted);
    EXPECT_EQ(second.replayed_evaluations, first.evaluations);
    EXPECT_GT(second.evaluations, first.evaluations);

    // Stopped before resuming: the recorded evaluations are still replayed (whichever thread reaches its start
    // late), nothing new is simulated, and the checkpoint and the best so far are kept.
    stop = true;
    QuadraticEnsemble p_stopped = MakeQuadratic();
    TuneSummary stopped;
    Tune(o, &p_stopped, &stopped);
    expect_streamed_history(stopped, "stopped while replaying");
    EXPECT_EQ(stopped.termination, TuneTermination::kInterrupted);
    EXPECT_EQ(p_stopped.calls.load(), 0);
    EXPECT_EQ(stopped.evaluations, second.evaluations);
    EXPECT_EQ(stopped.replayed_evaluations, second.evaluations);
    EXPECT_EQ(stopped.best.cost, second.best.cost);

    stop = false;
    QuadraticEnsemble p3 = MakeQuadratic();
    Tune(o, &p3, &last);
    expect_streamed_history(last, "last");
    EXPECT_EQ(last.replayed_evaluations, second.evaluations);
    EXPECT_EQ(last.rollouts, 4LL * (reference.evaluations - second.evaluations));
    ExpectSameHistory(reference, last);

    // Resuming a finished run replays everything and simulates nothing.
    QuadraticEnsemble p4 = MakeQuadratic();
    TuneSummary again;
    Tune(o, &p4, &again);
    EXPECT_EQ(again.rollouts, 0);
    ExpectSameHistory(reference, again);
    expect_streamed_history(again, "again");
    std::remove(ck.c_str());
    std::remove(history.c_str());
  }
}

// Reads the checkpoint and the streamed history from inside the rollouts (single-threaded use only).
class OutputWatcher : public QuadraticEnsemble {
 public:
  OutputWatcher(std::string checkpoint, std::string history)
      : QuadraticEnsemble(QuadraticVariables(), QuadraticCentres()), checkpoint_(checkpoint), history_(history) {}
  ScenarioOutcome Outcome(const std::vector<double>& x, int s) const override {
    if (s == 0 && std::filesystem::exists(checkpoint_)) {
      const TuneCheckpoint c = ReadCheckpoint(checkpoint_);
      size_t n = c.has_initial ? 1 : 0;
      for (const auto& st : c.starts) n += st.size();
      seen.push_back(static_cast<int>(n));
      checkpoint_text.push_back(ReadFileToString(checkpoint_));
      history_text.push_back(ReadFileToString(history_));
    }
    return QuadraticEnsemble::Outcome(x, s);
  }
  mutable std::vector<int> seen;
  mutable std::vector<std::string> checkpoint_text, history_text;

 private:
  std::string checkpoint_, history_;
};

size_t Lines(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

// With interval 0 the checkpoint holds every finished evaluation when the next one starts, and it only ever
// grows by that evaluation's line: what was on disk before is never rewritten (the cost of a checkpoint is one
// record, whatever the count). history.csv grows the same way, a row per finished evaluation.
TEST(Tuner, CheckpointAndHistoryGrowByOneLinePerEvaluation) {
  const std::string ck = TempPath("interval.jsonl"), history = TempPath("interval.csv");
  std::remove(ck.c_str());
  OutputWatcher p(ck, history);
  TuneOptions o = Quiet();
  o.max_evaluations = 12;
  o.checkpoint_path = ck;
  o.history_path = history;
  o.checkpoint_interval_seconds = 0.0;
  TuneSummary s;
  Tune(o, &p, &s);
  // Evaluation k (k >= 1) starts with k finished evaluations on disk.
  ASSERT_EQ(p.seen.size(), static_cast<size_t>(s.evaluations - 1));
  const std::string final_checkpoint = ReadFileToString(ck), final_history = ReadFileToString(history);
  EXPECT_EQ(final_history, FormatCsv(TuneHistoryTable(s)));
  for (size_t k = 0; k < p.seen.size(); ++k) {
    EXPECT_EQ(p.seen[k], static_cast<int>(k + 1));
    EXPECT_EQ(Lines(p.checkpoint_text[k]), k + 2) << "header + " << k + 1 << " records";
    EXPECT_EQ(final_checkpoint.compare(0, p.checkpoint_text[k].size(), p.checkpoint_text[k]), 0) << k;
    EXPECT_EQ(Lines(p.history_text[k]), k + 2) << "header + " << k + 1 << " rows";
    EXPECT_EQ(final_history.compare(0, p.history_text[k].size(), p.history_text[k]), 0) << k;
  }
  std::remove(ck.c_str());
  std::remove(history.c_str());
}

// Several starts at once: a later start's rows wait until the earlier starts end, so the file is in history
// order (initial, start 0, start 1, ...) and the same bytes for any thread count.
TEST(Tuner, StreamedHistoryIsInHistoryOrderForAnyThreadCount) {
  std::string bytes[2];
  for (int threads : {1, 2}) {
    const std::string history = TempPath("order_" + std::to_string(threads) + ".csv");
    QuadraticEnsemble p = MakeQuadratic();
    TuneOptions o = Quiet();
    o.num_starts = 3;
    o.max_evaluations = 60;
    o.num_threads = threads;
    o.history_path = history;
    TuneSummary s;
    Tune(o, &p, &s);
    bytes[threads - 1] = ReadFileToString(history);
    EXPECT_EQ(bytes[threads - 1], FormatCsv(TuneHistoryTable(s)));
    const CsvTable t = ParseCsv(bytes[threads - 1], history);
    const std::vector<double>& start = t.Column("start", history);
    EXPECT_TRUE(std::is_sorted(start.begin(), start.end()));
    EXPECT_EQ(start.front(), -1.0);
    EXPECT_EQ(start.back(), 2.0);
    std::remove(history.c_str());
  }
  EXPECT_EQ(bytes[0], bytes[1]);
}

TEST(Tuner, ResumeWithALargerBudgetContinuesAFinishedRun) {
  const std::string ck = TempPath("extend.json");
  std::remove(ck.c_str());
  TuneOptions o = Quiet();
  o.algorithm = TuneAlgorithm::kCrs2;
  o.max_evaluations = 80;
  QuadraticEnsemble ref_problem = MakeQuadratic();
  TuneSummary reference, short_run, extended;
  Tune(o, &ref_problem, &reference);
  o.checkpoint_path = ck;
  o.max_evaluations = 30;
  QuadraticEnsemble p1 = MakeQuadratic();
  Tune(o, &p1, &short_run);
  EXPECT_EQ(short_run.evaluations, 31);
  o.max_evaluations = 80;
  o.resume = true;
  QuadraticEnsemble p2 = MakeQuadratic();
  Tune(o, &p2, &extended);
  EXPECT_EQ(extended.replayed_evaluations, 31);
  ExpectSameHistory(reference, extended);
  std::remove(ck.c_str());
}

TEST(Tuner, StopBeforeTheFirstEvaluationLeavesAnEmptyHistory) {
  QuadraticEnsemble p = MakeQuadratic();
  std::atomic<bool> stop{true};
  TuneOptions o = Quiet();
  o.stop_flag = &stop;
  TuneSummary s;
  Tune(o, &p, &s);
  EXPECT_EQ(s.termination, TuneTermination::kInterrupted);
  EXPECT_TRUE(s.history.empty());
  EXPECT_EQ(p.calls.load(), 0);
}

TEST(Tuner, ResumeRefusesAnotherRunsCheckpoint) {
  const std::string ck = TempPath("identity.json");
  std::remove(ck.c_str());
  TuneOptions o = Quiet();
  o.max_evaluations = 20;
  o.checkpoint_path = ck;
  QuadraticEnsemble p = MakeQuadratic();
  TuneSummary s;
  Tune(o, &p, &s);
  o.resume = true;
  o.seed = 99;
  try {
    Tune(o, &p, &s);
    ADD_FAILURE() << "resumed with another seed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(ck + ": identity.seed: "), std::string::npos) << e.what();
  }
  o.seed = 1;
  // A tampered point is caught by the replay check.
  TuneCheckpoint c = ReadCheckpoint(ck);
  ASSERT_GE(c.starts[0].size(), 3u);
  c.starts[0][2].u[0] += 1e-12;
  WriteCheckpoint(ck, c);
  try {
    Tune(o, &p, &s);
    ADD_FAILURE() << "replayed a tampered checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("starts[0][2]: the optimiser asked for a different point"),
              std::string::npos)
        << e.what();
  }
  std::remove(ck.c_str());
  EXPECT_THROW(Tune(o, &p, &s), InputError);  // no checkpoint at all
}

class ThrowingProblem : public QuadraticEnsemble {
 public:
  ThrowingProblem() : QuadraticEnsemble(QuadraticVariables(), QuadraticCentres()) {}
  ScenarioOutcome Outcome(const std::vector<double>& x, int s) const override {
    if (++count_ > 37) throw std::runtime_error("rollout exploded");
    return QuadraticEnsemble::Outcome(x, s);
  }
  mutable std::atomic<int> count_{0};
};

TEST(Tuner, ProblemExceptionsPropagateAfterEveryThreadStopped) {
  ThrowingProblem p;
  TuneOptions o = Quiet();
  o.num_threads = 2;
  o.num_starts = 2;
  try {
    TuneSummary s;
    Tune(o, &p, &s);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "rollout exploded");
  }
}

TEST(Tuner, OptionsValidationMessages) {
  std::string why;
  TuneOptions o;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.max_evaluations = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "TuneOptions::max_evaluations = 0; must be > 0");
  o = TuneOptions{};
  o.num_starts = 5;
  o.max_evaluations = 4;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "TuneOptions::num_starts = 5; must be <= max_evaluations = 4");
  o = TuneOptions{};
  o.quantile = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "TuneOptions::quantile = 1.5; must be in [0, 1]");
  o = TuneOptions{};
  o.divergence_penalty = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.IsValid(&why));
  o = TuneOptions{};
  o.num_threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "TuneOptions::num_threads = 0; must be > 0");
  o = TuneOptions{};
  o.resume = true;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "TuneOptions::resume needs a checkpoint_path");

  o = TuneOptions{};
  o.max_evaluations = 0;
  QuadraticEnsemble p = MakeQuadratic();
  TuneSummary s;
  EXPECT_THROW(Tune(o, &p, &s), std::invalid_argument);
  QuadraticEnsemble inverted({{"k", 2.0, 1.0, 1.5, false}}, {{0.0}});
  try {
    Tune(TuneOptions{}, &inverted, &s);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Tune: variable 'k': lower = 2 >= upper = 1");
  }
  QuadraticEnsemble empty({{"k", 0.0, 1.0, 0.5, false}}, {});
  EXPECT_THROW(Tune(TuneOptions{}, &empty, &s), std::invalid_argument);
}

TEST(Tuner, TerminationNamesRoundTrip) {
  for (TuneTermination t : {TuneTermination::kConverged, TuneTermination::kMaxEvaluations,
                            TuneTermination::kMaxWallTime, TuneTermination::kInterrupted, TuneTermination::kFailure}) {
    TuneTermination b = TuneTermination::kFailure;
    ASSERT_TRUE(StringToTuneTermination(TuneTerminationToString(t), &b));
    EXPECT_EQ(t, b);
  }
  TuneTermination b;
  EXPECT_FALSE(StringToTuneTermination("done", &b));
}

}  // namespace
}  // namespace t3tune
