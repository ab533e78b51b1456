#include "t3tune/tune/tuner.hpp"

#include <nlopt.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "progress_meter.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/tune/scenario_executor.hpp"
#include "t3tune/tune/start_design.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"
#include "t3tune/tune/tune_history.hpp"
#include "t3tune/tune/variable_scaling.hpp"
#include "t3tune/tune/tune_limits.hpp"

// The tuner's OpenMP: the starts as tasks (the executor adds each candidate's scenarios as tasks below them).
// Without OpenMP the same code runs the tasks in place, in order.
#include "openmp_tasks.hpp"

namespace t3tune {
namespace {

nlopt_algorithm ToNlopt(TuneAlgorithm a) {
  switch (a) {
    case TuneAlgorithm::kBobyqa: return NLOPT_LN_BOBYQA;
    case TuneAlgorithm::kSbplx: return NLOPT_LN_SBPLX;
    case TuneAlgorithm::kCobyla: return NLOPT_LN_COBYLA;
    case TuneAlgorithm::kNelderMead: return NLOPT_LN_NELDERMEAD;
    case TuneAlgorithm::kCrs2: return NLOPT_GN_CRS2_LM;
    case TuneAlgorithm::kIsres: return NLOPT_GN_ISRES;
    case TuneAlgorithm::kDirect: return NLOPT_GN_DIRECT_L;
    case TuneAlgorithm::kEsch: return NLOPT_GN_ESCH;
  }
  return NLOPT_LN_BOBYQA;
}

std::string ResultName(nlopt_result r) {
  const char* s = nlopt_result_to_string(r);
  return s != nullptr ? s : std::to_string(static_cast<int>(r));
}

bool Fail(std::string* why, const std::string& message) {
  if (why != nullptr) *why = message;
  return false;
}

// The parts of a run that must be the same for a checkpoint to be replayed exactly. The budget and the thread
// count may change between sessions: they do not change any evaluation.
nlohmann::json RunIdentity(const TuneOptions& o, const std::vector<TuningVariable>& vars, int num_scenarios,
                           const std::string& fingerprint) {
  nlohmann::json v = nlohmann::json::array();
  for (const TuningVariable& t : vars) {
    v.push_back({{"name", t.name}, {"lower", t.lower}, {"upper", t.upper}, {"initial", t.initial},
                 {"log_scale", t.log_scale}});
  }
  return {{"algorithm", TuneAlgorithmToString(o.algorithm)},
          {"seed", o.seed},
          {"num_starts", o.num_starts},
          {"aggregate", TuneAggregateToString(o.aggregate)},
          {"quantile", o.quantile},
          {"divergence_penalty", o.divergence_penalty},
          {"initial_step", o.initial_step},
          {"ftol_rel", o.ftol_rel},
          {"xtol_rel", o.xtol_rel},
          {"variables", v},
          {"num_scenarios", num_scenarios},
          {"problem", fingerprint}};
}

class TuneRun {
 public:
  TuneRun(const TuneOptions& options, TuningProblem* problem)
      : options_(options), problem_(problem), session_start_(std::chrono::steady_clock::now()) {}

  void Run(TuneSummary* summary);

 private:
  struct StartState {
    TuneRun* run = nullptr;
    int index = 0;
    std::vector<double> u0;
    int max_evaluations = 0;
    unsigned long nlopt_seed = 0;
    nlopt_opt opt = nullptr;
    nlopt_result result = NLOPT_FAILURE;
    bool budget_spent = false;  // we force-stopped it at max_evaluations (some NLopt codes overshoot maxeval)
    bool done = false;          // its task has returned (under mutex_)
    std::string error;
    std::vector<EvaluationRecord> records;          // appended only by the start's own task, under mutex_
    const std::vector<EvaluationRecord>* replay = nullptr;
  };

  static double Objective(unsigned n, const double* u, double* grad, void* data);
  double Evaluate(StartState* st, const double* u);
  void RunStart(StartState* st);
  // Evaluates every scenario at x through the executor, fills outcomes and the aggregate; false when cut short.
  bool EvaluateCandidate(EvaluationRecord* rec);
  // Keeps an evaluation (st null: the initial one); a simulated one goes to the checkpoint too.
  void Record(StartState* st, EvaluationRecord rec, bool replayed);
  bool StopNow();
  double Elapsed() const {
    return prior_elapsed_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_).count();
  }
  double SessionElapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_).count();
  }
  void SaveError(std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = e;
    failed_ = true;
  }
  void FlushCheckpointLocked(bool always);
  // Writes the history rows that are now known in history order (see TuneOptions::history_path).
  void StreamHistoryLocked();
  // The records a start reports: a session stopped while still replaying keeps the checkpoint's, so its best
  // never regresses.
  static const std::vector<EvaluationRecord>& ReportedRecords(const StartState& st) {
    return st.replay != nullptr && st.replay->size() > st.records.size() ? *st.replay : st.records;
  }

  const TuneOptions& options_;
  TuningProblem* problem_;
  std::unique_ptr<ScenarioExecutor> own_executor_;  // when the options name none
  ScenarioExecutor* executor_ = nullptr;
  std::vector<TuningVariable> vars_;
  int num_scenarios_ = 0;
  int threads_ = 1;
  nlohmann::json identity_;

  std::chrono::steady_clock::time_point session_start_;
  double prior_elapsed_ = 0.0;
  std::chrono::steady_clock::time_point last_checkpoint_{};

  mutable std::mutex mutex_;  // guards records appends, the counters below, the checkpoint file, the meter
  bool has_initial_ = false;
  EvaluationRecord initial_;
  std::vector<StartState> starts_;
  TuneCheckpoint resume_;
  CheckpointAppender checkpoint_;
  std::unique_ptr<HistoryCsvWriter> history_;
  int history_start_ = -1;  // the next history row: the initial one (-1), else starts_[history_start_]'s
  size_t history_index_ = 0;
  int evaluations_ = 0;
  int simulated_ = 0;
  int replayed_ = 0;
  double best_seen_ = 0.0;
  std::unique_ptr<ProgressMeter> meter_;

  std::atomic<long long> rollouts_{0};
  std::atomic<bool> interrupted_{false}, timed_out_{false}, failed_{false};
  std::exception_ptr error_;
};

bool TuneRun::StopNow() {
  if (failed_.load()) return true;
  if (options_.stop_flag != nullptr && options_.stop_flag->load()) {
    interrupted_ = true;
    return true;
  }
  if (options_.max_wall_seconds > 0.0 && Elapsed() >= options_.max_wall_seconds) {
    timed_out_ = true;
    return true;
  }
  return false;
}

bool TuneRun::EvaluateCandidate(EvaluationRecord* rec) {
  try {
    if (!executor_->Evaluate(rec->x, &rec->outcomes, [this] { return StopNow(); })) return false;
  } catch (...) {
    SaveError(std::current_exception());
    return false;
  }
  rollouts_.fetch_add(num_scenarios_);
  // The reduction, in scenario order: the same bytes whichever thread or process ran which rollout.
  rec->scenario_costs.resize(rec->outcomes.size());
  rec->num_diverged = 0;
  for (size_t s = 0; s < rec->outcomes.size(); ++s) {
    rec->scenario_costs[s] = PenalizedScenarioCost(rec->outcomes[s], options_.divergence_penalty);
    rec->num_diverged += rec->outcomes[s].diverged || !std::isfinite(rec->outcomes[s].cost);
  }
  rec->cost = AggregateCosts(rec->scenario_costs, options_.aggregate, options_.quantile);
  return true;
}

double TuneRun::Objective(unsigned n, const double* u, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only
  auto* st = static_cast<StartState*>(data);
  try {
    return st->run->Evaluate(st, u);
  } catch (...) {  // nothing may unwind through NLopt's C code
    st->run->SaveError(std::current_exception());
    nlopt_force_stop(st->opt);
    return 2.0 * st->run->options_.divergence_penalty;
  }
}

double TuneRun::Evaluate(StartState* st, const double* u) {
  // Whatever is returned after a forced stop is never recorded; keep it finite anyway.
  const double stop_value = 2.0 * options_.divergence_penalty;
  const size_t k = st->records.size();
  if (k >= static_cast<size_t>(st->max_evaluations)) {
    st->budget_spent = true;
    nlopt_force_stop(st->opt);
    return stop_value;
  }
  // A recorded evaluation is replayed even after a stop request: replay costs microseconds, and finishing it
  // makes what a resumed session reports independent of when each start's task got a thread.
  const bool can_replay = st->replay != nullptr && k < st->replay->size();
  if (can_replay ? failed_.load() : StopNow()) {
    nlopt_force_stop(st->opt);
    return stop_value;
  }
  EvaluationRecord rec;
  rec.start = st->index;
  rec.index_in_start = static_cast<int>(k);
  rec.u.assign(u, u + vars_.size());
  bool replayed = false;
  if (can_replay) {
    const EvaluationRecord& old = (*st->replay)[k];
    if (old.u != rec.u) {
      throw InputError(options_.checkpoint_path + ": starts[" + std::to_string(st->index) + "][" +
                       std::to_string(k) +
                       "]: the optimiser asked for a different point than recorded, so this checkpoint cannot be "
                       "replayed exactly; rerun without --resume");
    }
    rec = old;
    replayed = true;
  } else {
    rec.x = ToVariables(vars_, rec.u);
    if (!EvaluateCandidate(&rec)) {
      nlopt_force_stop(st->opt);
      return stop_value;
    }
  }
  const double cost = rec.cost;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++evaluations_;
    (replayed ? replayed_ : simulated_) += 1;
  }
  Record(st, std::move(rec), replayed);
  return cost;
}

void TuneRun::Record(StartState* st, EvaluationRecord rec, bool replayed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (rec.cost < best_seen_) best_seen_ = rec.cost;
  const double cost = rec.cost;
  // Replayed records are in the checkpoint already; the file only ever grows by new ones.
  if (!options_.checkpoint_path.empty() && !replayed) checkpoint_.Add(rec, Elapsed());
  if (st != nullptr) {
    st->records.push_back(std::move(rec));
  } else {
    initial_ = std::move(rec);
    has_initial_ = true;
  }
  StreamHistoryLocked();
  meter_->Update(evaluations_, simulated_, best_seen_, Elapsed(), SessionElapsed(), false);
  if (options_.on_progress) {
    options_.on_progress({evaluations_, options_.max_evaluations + 1, cost, best_seen_, Elapsed()});
  }
  if (!options_.checkpoint_path.empty() &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count() >=
          options_.checkpoint_interval_seconds) {
    FlushCheckpointLocked(false);
  }
}

void TuneRun::FlushCheckpointLocked(bool always) {
  checkpoint_.Flush(Elapsed(), always);
  last_checkpoint_ = std::chrono::steady_clock::now();
}

void TuneRun::StreamHistoryLocked() {
  if (!history_) return;
  if (history_start_ == -1) {
    if (!has_initial_) return;
    history_->Add(initial_);
    history_start_ = 0;
  }
  while (history_start_ < static_cast<int>(starts_.size())) {
    const StartState& st = starts_[static_cast<size_t>(history_start_)];
    if (history_index_ < st.records.size()) {
      history_->Add(st.records[history_index_++]);
      continue;
    }
    // A start whose report is still its checkpoint's records is left to the end of the run.
    if (!st.done || &ReportedRecords(st) != &st.records) return;
    ++history_start_;
    history_index_ = 0;
  }
}

void TuneRun::RunStart(StartState* st) {
  const unsigned n = static_cast<unsigned>(vars_.size());
  st->opt = nlopt_create(ToNlopt(options_.algorithm), n);
  if (st->opt == nullptr) {
    st->error = "nlopt_create failed";
    return;
  }
  nlopt_set_lower_bounds1(st->opt, 0.0);
  nlopt_set_upper_bounds1(st->opt, 1.0);
  nlopt_set_min_objective(st->opt, &TuneRun::Objective, st);
  nlopt_set_maxeval(st->opt, st->max_evaluations);
  nlopt_set_ftol_rel(st->opt, options_.ftol_rel);
  nlopt_set_xtol_rel(st->opt, options_.xtol_rel);
  if (!IsGlobalAlgorithm(options_.algorithm)) nlopt_set_initial_step1(st->opt, options_.initial_step);
  // NLopt's RNG is thread-local and a tied task stays on its thread: seeding here makes CRS2/ISRES/ESCH
  // reproducible whichever thread runs the start.
  nlopt_srand(st->nlopt_seed);
  std::vector<double> u = st->u0;
  double f = 0.0;
  st->result = nlopt_optimize(st->opt, u.data(), &f);
  if (st->result == NLOPT_FORCED_STOP && st->budget_spent) st->result = NLOPT_MAXEVAL_REACHED;
  if (st->result < 0 && st->result != NLOPT_FORCED_STOP && st->result != NLOPT_ROUNDOFF_LIMITED) {
    const char* msg = nlopt_get_errmsg(st->opt);
    st->error = ResultName(st->result) + (msg != nullptr ? std::string(": ") + msg : std::string());
  }
  nlopt_destroy(st->opt);
  st->opt = nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  st->done = true;
  StreamHistoryLocked();
}

void TuneRun::Run(TuneSummary* summary) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument(why);
  vars_ = problem_->Variables();
  num_scenarios_ = problem_->NumScenarios();
  if (vars_.empty()) throw std::invalid_argument("Tune: the problem has no decision variables");
  for (const TuningVariable& v : vars_) {
    if (!IsValidVariable(v, &why)) throw std::invalid_argument("Tune: " + why);
  }
  if (num_scenarios_ < 1) throw std::invalid_argument("Tune: the problem has no scenarios");
  if (options_.executor != nullptr) {
    executor_ = options_.executor;
  } else {
    own_executor_ = MakeThreadExecutor(options_.num_threads);
    executor_ = own_executor_.get();
  }
  threads_ = executor_->NumThreads();
  identity_ = RunIdentity(options_, vars_, num_scenarios_, problem_->Fingerprint());

  if (options_.resume) {
    if (!std::filesystem::exists(options_.checkpoint_path)) {
      throw InputError(options_.checkpoint_path + ": no checkpoint to resume from");
    }
    resume_ = ReadCheckpoint(options_.checkpoint_path);
    const std::string diff = FirstIdentityDifference(resume_.identity, identity_);
    if (!diff.empty()) {
      throw InputError::AtKey(options_.checkpoint_path, "identity." + diff,
                              "the checkpoint was written by a different run (spec or options differ); "
                              "rerun without --resume");
    }
    if (resume_.starts.size() > static_cast<size_t>(options_.num_starts)) {
      throw InputError::AtKey(options_.checkpoint_path, "starts", "more starts than num_starts");
    }
    prior_elapsed_ = resume_.elapsed_seconds;
    checkpoint_.Continue(options_.checkpoint_path, resume_);
  } else if (!options_.checkpoint_path.empty()) {
    checkpoint_.StartNew(options_.checkpoint_path, identity_);
  }
  if (!options_.history_path.empty()) {
    std::vector<std::string> variable_names, scenario_names;
    for (const TuningVariable& v : vars_) variable_names.push_back(v.name);
    for (int s = 0; s < num_scenarios_; ++s) scenario_names.push_back(problem_->ScenarioName(s));
    history_ = std::make_unique<HistoryCsvWriter>(options_.history_path, variable_names, scenario_names);
  }
  executor_->Prepare(problem_);

  const int budget = options_.max_evaluations;
  meter_ = std::make_unique<ProgressMeter>(options_.show_progress, budget + 1, options_.max_wall_seconds);
  best_seen_ = 2.0 * options_.divergence_penalty;
  last_checkpoint_ = std::chrono::steady_clock::now();

  std::vector<double> initial_x;
  for (const TuningVariable& v : vars_) initial_x.push_back(v.initial);
  const std::vector<double> u0 = ToUnits(vars_, initial_x);
  const std::vector<std::vector<double>> design = MakeStartDesign(u0, options_.num_starts, options_.seed);
  starts_.resize(static_cast<size_t>(options_.num_starts));
  std::uint64_t seed_state = options_.seed;
  for (int s = 0; s < options_.num_starts; ++s) {
    StartState& st = starts_[static_cast<size_t>(s)];
    st.run = this;
    st.index = s;
    st.u0 = design[static_cast<size_t>(s)];
    st.max_evaluations = budget / options_.num_starts + (s < budget % options_.num_starts ? 1 : 0);
    st.nlopt_seed = static_cast<unsigned long>(SplitMix64(&seed_state));
    if (s < static_cast<int>(resume_.starts.size())) st.replay = &resume_.starts[static_cast<size_t>(s)];
  }

  T3TUNE_OMP(omp parallel num_threads(threads_))
  T3TUNE_OMP(omp single)
  try {
    // Evaluation 0: the initial point (also what `initial_cost` reports), from the checkpoint when it has it.
    bool have_initial = false;
    if (resume_.has_initial) {
      EvaluationRecord rec = resume_.initial;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++evaluations_;
        ++replayed_;
      }
      Record(nullptr, std::move(rec), /*replayed=*/true);
      have_initial = true;
    } else if (!StopNow()) {
      EvaluationRecord rec;
      rec.start = -1;
      rec.u = u0;
      rec.x = initial_x;  // exactly the given values (ToVariables(u0) may differ in the last bit)
      if (EvaluateCandidate(&rec)) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          ++evaluations_;
          ++simulated_;
        }
        Record(nullptr, std::move(rec), /*replayed=*/false);
        have_initial = true;
      }
    }
    if (have_initial) {
      // An executor that takes one candidate at a time (MPI) gets the starts one after the other: each start
      // is a pure function of its seed, so only the order of the work changes, never the history.
      const bool concurrent = executor_->AllowsConcurrentEvaluations();
      for (int s = 0; s < options_.num_starts; ++s) {
        StartState* st = &starts_[static_cast<size_t>(s)];
        T3TUNE_OMP(omp task firstprivate(st) if (concurrent))
        {
          try {
            RunStart(st);
          } catch (...) {
            SaveError(std::current_exception());
          }
        }
      }
    }
  } catch (...) {  // nothing may leave the parallel region
    SaveError(std::current_exception());
  }

  {
    std::lock_guard<std::mutex> lock(mutex_);
    meter_->Update(evaluations_, simulated_, best_seen_, Elapsed(), SessionElapsed(), true);
    meter_->Finish();
    if (!options_.checkpoint_path.empty() && (has_initial_ || resume_.has_initial) && !error_) {
      try {
        FlushCheckpointLocked(true);
      } catch (...) {
        error_ = std::current_exception();
      }
    }
  }
  if (error_) std::rethrow_exception(error_);

  // Assemble the summary in the canonical order.
  TuneSummary& out = *summary;
  out = TuneSummary{};
  out.algorithm = options_.algorithm;
  out.aggregate = options_.aggregate;
  out.quantile = options_.quantile;
  out.num_threads = threads_;
  out.num_processes = executor_->NumProcesses();
  out.executor = executor_->Stats();
  out.num_starts = options_.num_starts;
  out.seed = options_.seed;
  for (const TuningVariable& v : vars_) out.variable_names.push_back(v.name);
  for (int s = 0; s < num_scenarios_; ++s) out.scenario_names.push_back(problem_->ScenarioName(s));
  out.term_names = problem_->TermNames();
  if (has_initial_) {
    out.initial = initial_;
    out.history.push_back(initial_);
  }
  std::string failures;
  bool any_maxeval = false;
  for (const StartState& st : starts_) {
    TuneStartReport rep;
    rep.start_x = st.index == 0 ? initial_x : ToVariables(vars_, st.u0);
    const std::vector<EvaluationRecord>& records = ReportedRecords(st);
    rep.evaluations = static_cast<int>(records.size());
    rep.best_cost = 2.0 * options_.divergence_penalty;
    for (const EvaluationRecord& r : records) {
      out.history.push_back(r);
      if (r.cost < rep.best_cost) rep.best_cost = r.cost;
    }
    rep.nlopt_result = has_initial_ ? ResultName(st.result) : "NOT_STARTED";
    any_maxeval = any_maxeval || st.result == NLOPT_MAXEVAL_REACHED;
    if (!st.error.empty()) failures += " start " + std::to_string(st.index) + ": " + st.error + ";";
    out.starts.push_back(std::move(rep));
  }
  out.best = out.initial;
  for (size_t k = 0; k < out.history.size(); ++k) {
    if (out.history[k].cost < out.best.cost) {  // strict: the earliest wins ties
      out.best = out.history[k];
      out.best_evaluation = static_cast<int>(k);
    }
  }
  out.evaluations = static_cast<int>(out.history.size());
  if (history_) {
    // What the stream could not write during the run (rows of a start that ended still replaying) follows
    // now: the rows written so far are a prefix of out.history, in the same order.
    for (size_t k = history_->rows(); k < out.history.size(); ++k) history_->Add(out.history[k]);
    history_->Finish();
    out.history_path = history_->path();
  }
  out.replayed_evaluations = replayed_;
  out.rollouts = rollouts_.load();
  out.session_seconds = SessionElapsed();
  out.wall_seconds = Elapsed();
  if (interrupted_) {
    out.termination = TuneTermination::kInterrupted;
    out.message = "interrupted; the best so far is kept";
  } else if (timed_out_) {
    out.termination = TuneTermination::kMaxWallTime;
    out.message = "wall-time budget of " + FormatDuration(options_.max_wall_seconds) + " reached";
  } else if (!failures.empty()) {
    out.termination = TuneTermination::kFailure;
    out.message = "NLopt failed:" + failures;
  } else if (any_maxeval) {
    out.termination = TuneTermination::kMaxEvaluations;
    out.message = "evaluation budget of " + std::to_string(budget) + " reached";
  } else {
    out.termination = TuneTermination::kConverged;
    out.message = "every start met its tolerance";
  }
}

}  // namespace

bool TuneOptions::IsValid(std::string* why) const {
  const auto num = [](double v) { return FormatDouble(v); };
  if (num_starts < 1 || num_starts > kMaxTuneStarts) {
    return Fail(why, "TuneOptions::num_starts = " + std::to_string(num_starts) + "; must be in [1, " +
                         std::to_string(kMaxTuneStarts) + "]");
  }
  if (max_evaluations < 1) {
    return Fail(why, "TuneOptions::max_evaluations = " + std::to_string(max_evaluations) + "; must be > 0");
  }
  if (num_starts > max_evaluations) {
    return Fail(why, "TuneOptions::num_starts = " + std::to_string(num_starts) + "; must be <= max_evaluations = " +
                         std::to_string(max_evaluations));
  }
  if (!(max_wall_seconds >= 0.0) || !std::isfinite(max_wall_seconds)) {
    return Fail(why, "TuneOptions::max_wall_seconds = " + num(max_wall_seconds) + "; must be >= 0 (0: no limit)");
  }
  if (num_threads < 1) return Fail(why, "TuneOptions::num_threads = " + std::to_string(num_threads) + "; must be > 0");
  if (!(quantile >= 0.0 && quantile <= 1.0)) {
    return Fail(why, "TuneOptions::quantile = " + num(quantile) + "; must be in [0, 1]");
  }
  if (!(divergence_penalty > 0.0) || !std::isfinite(divergence_penalty)) {
    return Fail(why, "TuneOptions::divergence_penalty = " + num(divergence_penalty) + "; must be finite and > 0");
  }
  if (!(initial_step > 0.0 && initial_step <= 0.5)) {
    return Fail(why, "TuneOptions::initial_step = " + num(initial_step) + "; must be in (0, 0.5]");
  }
  if (!(ftol_rel >= 0.0) || !(xtol_rel >= 0.0)) {
    return Fail(why, "TuneOptions::ftol_rel and xtol_rel must be >= 0");
  }
  if (!(checkpoint_interval_seconds >= 0.0)) {
    return Fail(why, "TuneOptions::checkpoint_interval_seconds = " + num(checkpoint_interval_seconds) +
                         "; must be >= 0");
  }
  if (resume && checkpoint_path.empty()) return Fail(why, "TuneOptions::resume needs a checkpoint_path");
  return true;
}

std::string TuneSummary::BriefReport() const {
  char buf[512];
  const double drop = initial.cost != 0.0 ? 100.0 * (initial.cost - best.cost) / std::fabs(initial.cost) : 0.0;
  std::snprintf(buf, sizeof(buf),
                "%s x%d: cost %.6g -> %.6g (%.1f %% lower) in %d evaluations (%d replayed), %s on %d process(es) x %d "
                "thread(s): %s",
                TuneAlgorithmToString(algorithm), num_starts, initial.cost, best.cost, drop, evaluations,
                replayed_evaluations, FormatDuration(wall_seconds).c_str(), num_processes, num_threads,
                TuneTerminationToString(termination));
  return buf;
}

std::string TuneSummary::FullReport() const {
  std::ostringstream os;
  os << BriefReport() << "\n";
  os << "  ended: " << message << "\n";
  os << "  aggregate: " << TuneAggregateToString(aggregate);
  if (aggregate == TuneAggregate::kQuantile) os << " " << quantile;
  os << ", seed " << seed << ", rollouts this session " << rollouts << "\n";
  for (size_t s = 0; s < starts.size(); ++s) {
    os << "  start " << s << ": " << starts[s].evaluations << " evaluations, best " << starts[s].best_cost << ", "
       << starts[s].nlopt_result << "\n";
  }
  os << "  best:";
  for (size_t i = 0; i < variable_names.size() && i < best.x.size(); ++i) {
    os << " " << variable_names[i] << " = " << FormatDouble(best.x[i]);
  }
  os << "\n  scenario            initial        best\n";
  for (size_t s = 0; s < scenario_names.size(); ++s) {
    char line[256];
    const double a = s < initial.scenario_costs.size() ? initial.scenario_costs[s] : NAN;
    const double b = s < best.scenario_costs.size() ? best.scenario_costs[s] : NAN;
    std::snprintf(line, sizeof(line), "  %-18s %11.6g %11.6g\n", scenario_names[s].c_str(), a, b);
    os << line;
  }
  return os.str();
}

void Tune(const TuneOptions& options, TuningProblem* problem, TuneSummary* summary) {
  if (problem == nullptr || summary == nullptr) throw std::invalid_argument("Tune: null problem or summary");
  TuneRun run(options, problem);
  run.Run(summary);
}

}  // namespace t3tune
