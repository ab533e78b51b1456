// Automatic tuning: NLopt searches the decision variables of a TuningProblem, evaluating every candidate's
// scenarios as parallel rollouts and reducing them in scenario order, so the result is the same bytes for any
// thread count.
//
//   TuneOptions options;
//   options.algorithm = TuneAlgorithm::kBobyqa;
//   options.max_evaluations = 300;
//   options.num_threads = 2;
//   options.checkpoint_path = "out/checkpoint.jsonl";    // optional; records appended at intervals
//   options.history_path = "out/history.csv";            // optional; rows written as evaluations complete
//   std::string why;
//   if (!options.IsValid(&why)) ...;
//   TuneSummary summary;
//   Tune(options, &problem, &summary);
//   std::puts(summary.BriefReport().c_str());
//
// How a run is organised:
// - Evaluation 0 is the problem's initial point (its cost is `initial_cost`); it is not charged to the budget.
// - `num_starts` independent NLopt runs follow: start 0 from the initial point, the others from a seeded Latin
//   hypercube (start_design.hpp); each gets an equal share of `max_evaluations`. Starts run as OpenMP tasks and
//   a ScenarioExecutor (scenario_executor.hpp) runs each candidate's scenarios: by default as tasks below them,
//   one workspace per thread (TuningProblem::PrepareThreads); under MPI spread over the ranks, the starts then
//   one after the other on rank 0.
// - Determinism: every evaluation is a pure function of the point, NLopt's RNG is seeded per start, and the
//   history is ordered (initial, start 0, start 1, ...) whatever thread ran what. The best is the lowest cost in
//   that order (the earliest on ties). Only the wall-time budget makes a run depend on the machine.
// - Resume: NLopt cannot be paused, so a resumed run re-runs every start from the beginning and answers the
//   points already in the checkpoint from it (checking each is the same point, bit for bit) instead of
//   simulating; once past the recorded history it simulates as usual. An interrupted-then-resumed run therefore
//   ends exactly where the uninterrupted one does.
// - Stopping: setting *stop_flag (e.g. from a SIGINT handler) makes every start force-stop before its next
//   candidate (a candidate cut short is discarded, never recorded); the best so far is kept and the checkpoint
//   written. The termination is then kInterrupted.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "t3tune/core/enum_names.hpp"
#include "t3tune/tune/aggregate.hpp"
#include "t3tune/tune/evaluation_record.hpp"
#include "t3tune/tune/scenario_executor.hpp"
#include "t3tune/tune/tune_algorithm.hpp"
#include "t3tune/tune/tuning_problem.hpp"

namespace t3tune {

// What TuneOptions::on_progress receives after each recorded evaluation.
struct TuneProgress {
  int evaluations = 0;           // recorded so far, the initial one and replayed ones included
  int budget = 0;                // max_evaluations + 1 (the initial evaluation)
  double cost = 0.0;             // of the evaluation just recorded
  double best_cost = 0.0;        // the lowest so far
  double elapsed_seconds = 0.0;  // including previous sessions of a resumed run
};

struct TuneOptions {
  TuneAlgorithm algorithm = TuneAlgorithm::kBobyqa;
  int num_starts = 1;
  int max_evaluations = 200;       // over all starts, the initial evaluation excluded; > 0
  double max_wall_seconds = 0.0;   // 0: no limit; counts the time of previous sessions of a resumed run
  int num_threads = 1;             // > 0; 1 without OpenMP; read only when `executor` is null
  ScenarioExecutor* executor = nullptr;  // who runs the rollouts (MPI, ...); null: num_threads OpenMP threads
  std::uint64_t seed = 1;          // start design and NLopt's RNG
  TuneAggregate aggregate = TuneAggregate::kMean;
  double quantile = 0.9;           // in [0, 1], for kQuantile
  double divergence_penalty = 1e6; // finite, > 0; see aggregate.hpp
  double initial_step = 0.1;       // NLopt's initial step, normalised units, in (0, 0.5]
  double ftol_rel = 1e-9;          // NLopt stopping tolerances (>= 0)
  double xtol_rel = 1e-7;

  std::string checkpoint_path;     // empty: no checkpoint (format: tune_checkpoint.hpp)
  double checkpoint_interval_seconds = 10.0;  // >= 0; 0 appends after every evaluation
  bool resume = false;             // read checkpoint_path first and replay it
  // Empty: none. Else history.csv (tune_history.hpp) written row by row in history order while the run goes:
  // a row as soon as every row before it is known (with several starts running at once, a later start's rows
  // wait in the tuner's records until the earlier starts end). Rewritten from its first row by a resumed run.
  std::string history_path;

  bool show_progress = true;       // on stderr, only when it is a terminal
  const std::atomic<bool>* stop_flag = nullptr;  // polled before each candidate and scenario
  // Called after each recorded evaluation, under the tuner's lock, on whichever thread recorded it: keep it
  // short and never throw (a front end queues the event, e.g. for a Python callback on its own thread).
  std::function<void(const TuneProgress&)> on_progress;

  // On failure writes e.g. "TuneOptions::max_evaluations = 0; must be > 0" to *why.
  bool IsValid(std::string* why) const;
};

enum class TuneTermination { kConverged, kMaxEvaluations, kMaxWallTime, kInterrupted, kFailure };
inline constexpr EnumName<TuneTermination> kTuneTerminationNames[] = {
    {TuneTermination::kConverged, "converged"}, {TuneTermination::kMaxEvaluations, "max_evaluations"},
    {TuneTermination::kMaxWallTime, "max_wall_time"}, {TuneTermination::kInterrupted, "interrupted"},
    {TuneTermination::kFailure, "failure"}};
T3TUNE_ENUM_FUNCTIONS(TuneTermination, kTuneTerminationNames)

struct TuneStartReport {
  std::vector<double> start_x;
  int evaluations = 0;
  double best_cost = 0.0;          // the start's own best (finite), or the penalty scale if it evaluated nothing
  std::string nlopt_result;        // nlopt_result_to_string, e.g. "MAXEVAL_REACHED", "FORCED_STOP"
};

struct TuneSummary {
  TuneTermination termination = TuneTermination::kFailure;
  std::string message;             // why it ended, one line

  TuneAlgorithm algorithm = TuneAlgorithm::kBobyqa;
  TuneAggregate aggregate = TuneAggregate::kMean;
  double quantile = 0.0;
  int num_threads = 1;             // per process
  int num_processes = 1;           // MPI ranks
  ExecutorStats executor;          // this session's rollouts, bytes exchanged, rank 0's waiting
  int num_starts = 1;
  std::uint64_t seed = 1;
  std::vector<std::string> variable_names, scenario_names, term_names;

  EvaluationRecord initial;        // evaluation 0
  EvaluationRecord best;           // lowest cost in history order (initial when nothing beat it)
  int best_evaluation = 0;         // its index in history
  std::vector<EvaluationRecord> history;  // initial, then start 0's evaluations, start 1's, ...; empty when
                                          // stopped before the initial evaluation finished
  std::vector<TuneStartReport> starts;

  std::string history_path;        // the history.csv the run streamed (TuneOptions::history_path), or ""
  int evaluations = 0;             // history.size()
  int replayed_evaluations = 0;    // answered from the checkpoint in this session
  long long rollouts = 0;          // scenario rollouts simulated in this session
  double wall_seconds = 0.0;       // including previous sessions of a resumed run
  double session_seconds = 0.0;    // this session only

  double initial_cost() const { return initial.cost; }
  double best_cost() const { return best.cost; }
  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // several lines: per start and per scenario
};

// Runs the tuning. Throws std::invalid_argument when options are invalid or the problem is malformed
// (bad variables, no scenarios), InputError when the checkpoint cannot be read or belongs to another run.
// Exceptions thrown by the problem are rethrown after every thread has stopped.
void Tune(const TuneOptions& options, TuningProblem* problem, TuneSummary* summary);

}  // namespace t3tune
