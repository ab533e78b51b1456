#include "mpi_executor.hpp"

#ifdef T3TUNE_WITH_MPI

#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>

namespace t3tune {
namespace {

// Rank 0 broadcasts a command before every candidate (then x when it is kCommandEvaluate); the stop command
// needs nothing prepared, so rank 0 can always send it, even when it failed before its first candidate.
constexpr double kCommandEvaluate = 1.0;
constexpr double kCommandStop = 0.0;

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

[[noreturn]] void AbortJob(int rank, const std::string& what) {
  std::fprintf(stderr, "t3tune: MPI rank %d: %s; aborting the job\n", rank, what.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // not reached
}

// Fault injection for the tests of the abort path (tests/mpi_cli_test.cpp): T3TUNE_MPI_FAIL_AT="R:K" makes
// serving rank R throw, as a failing rollout would, on its K-th candidate (1-based). Unset: never.
struct InjectedFailure {
  int rank = -1;
  long candidate = 0;
};

InjectedFailure InjectedFailureFromEnvironment() {
  InjectedFailure f;
  const char* v = std::getenv("T3TUNE_MPI_FAIL_AT");
  if (v == nullptr || std::sscanf(v, "%d:%ld", &f.rank, &f.candidate) != 2) return InjectedFailure{};
  return f;
}

class MpiExecutor : public ScenarioExecutor {
 public:
  explicit MpiExecutor(int threads) : threads_(threads) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
      owns_mpi_ = true;
      if (provided < MPI_THREAD_SERIALIZED) {
        // Only rank 0's single coordinating thread calls MPI, but that thread need not be the main thread.
        AbortJob(0, "the MPI library does not provide MPI_THREAD_SERIALIZED");
      }
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }

  ~MpiExecutor() override {
    if (rank_ == 0 && size_ > 1) SendCommand(kCommandStop, {});
    if (owns_mpi_) MPI_Finalize();
  }

  int NumProcesses() const override { return size_; }
  int NumThreads() const override { return threads_; }
  bool IsCoordinator() const override { return rank_ == 0; }
  bool AllowsConcurrentEvaluations() const override { return false; }

  void Prepare(TuningProblem* problem) override {
    problem_ = problem;
    problem_->PrepareThreads(threads_);
    num_scenarios_ = problem_->NumScenarios();
    num_terms_ = static_cast<int>(problem_->TermNames().size());
    num_vars_ = static_cast<int>(problem_->Variables().size());
    // Scenario s belongs to rank s mod size: the shares differ by at most one scenario.
    mine_.clear();
    for (int s = rank_; s < num_scenarios_; s += size_) mine_.push_back(s);
    counts_.assign(static_cast<size_t>(size_), 0);
    displacements_.assign(static_cast<size_t>(size_), 0);
    for (int r = 0, offset = 0; r < size_; ++r) {
      const int share = num_scenarios_ > r ? (num_scenarios_ - r + size_ - 1) / size_ : 0;
      counts_[static_cast<size_t>(r)] = share * Stride();
      displacements_[static_cast<size_t>(r)] = offset;
      offset += counts_[static_cast<size_t>(r)];
    }
  }

  void Serve(TuningProblem* problem) override {
    Prepare(problem);
    std::vector<double> x(static_cast<size_t>(num_vars_));
    const auto never = [] { return false; };
    const InjectedFailure injected = InjectedFailureFromEnvironment();
    for (long candidate = 1;; ++candidate) {
      double command = kCommandStop;
      MPI_Bcast(&command, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      if (command == kCommandStop) break;
      MPI_Bcast(x.data(), num_vars_, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      std::vector<ScenarioOutcome> local;
      try {
        if (injected.rank == rank_ && injected.candidate == candidate) {
          throw std::runtime_error("injected by T3TUNE_MPI_FAIL_AT=" + std::to_string(rank_) + ":" +
                                   std::to_string(candidate));
        }
        EvaluateScenarioSubset(problem_, x, mine_, threads_, &local, never);
      } catch (const std::exception& e) {
        AbortJob(rank_, std::string("a rollout failed: ") + e.what());
      }
      const std::vector<double> packed = Pack(local);
      MPI_Gatherv(packed.data(), static_cast<int>(packed.size()), MPI_DOUBLE, nullptr, nullptr, nullptr,
                  MPI_DOUBLE, 0, MPI_COMM_WORLD);
    }
  }

  bool Evaluate(const std::vector<double>& x, std::vector<ScenarioOutcome>* outcomes,
                const std::function<bool()>& stop) override {
    if (rank_ != 0) throw std::logic_error("MpiExecutor::Evaluate on a serving rank");
    if (static_cast<int>(x.size()) != num_vars_) throw std::invalid_argument("MpiExecutor: wrong number of variables");
    std::lock_guard<std::mutex> lock(mutex_);  // one candidate in flight: the collectives must not interleave
    const Clock::time_point t0 = Clock::now();
    SendCommand(kCommandEvaluate, x);
    std::vector<ScenarioOutcome> local;
    bool done = false;
    std::exception_ptr error;
    try {
      done = EvaluateScenarioSubset(problem_, x, mine_, threads_, &local, stop);
    } catch (...) {
      error = std::current_exception();  // rethrown after the gather, so the collectives stay matched
      local.assign(mine_.size(), ScenarioOutcome{});
    }
    const Clock::time_point t1 = Clock::now();
    std::vector<double> packed = Pack(local);
    std::vector<double> all(static_cast<size_t>(num_scenarios_ * Stride()));
    MPI_Gatherv(packed.data(), static_cast<int>(packed.size()), MPI_DOUBLE, all.data(), counts_.data(),
                displacements_.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    const Clock::time_point t2 = Clock::now();
    stats_.busy_seconds += Seconds(t0, t2);
    stats_.wait_seconds += Seconds(t1, t2);
    stats_.bytes_received += 8.0 * static_cast<double>(all.size() - packed.size());
    if (error) std::rethrow_exception(error);
    if (!done) return false;
    outcomes->assign(static_cast<size_t>(num_scenarios_), ScenarioOutcome{});
    for (int r = 0; r < size_; ++r) {
      const double* p = all.data() + displacements_[static_cast<size_t>(r)];
      for (int s = r; s < num_scenarios_; s += size_, p += Stride()) Unpack(p, &(*outcomes)[static_cast<size_t>(s)]);
    }
    ++stats_.evaluations;
    stats_.rollouts += num_scenarios_;
    return true;
  }

  ExecutorStats Stats() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }

 private:
  // One outcome on the wire: cost, diverged, progress, then the problem's terms; doubles travel bit for bit.
  int Stride() const { return 3 + num_terms_; }

  std::vector<double> Pack(const std::vector<ScenarioOutcome>& outcomes) const {
    std::vector<double> v;
    v.reserve(outcomes.size() * static_cast<size_t>(Stride()));
    for (const ScenarioOutcome& o : outcomes) {
      if (static_cast<int>(o.terms.size()) != num_terms_) {
        AbortJob(rank_, "a scenario returned " + std::to_string(o.terms.size()) + " terms, the problem names " +
                            std::to_string(num_terms_));
      }
      v.push_back(o.cost);
      v.push_back(o.diverged ? 1.0 : 0.0);
      v.push_back(o.progress);
      v.insert(v.end(), o.terms.begin(), o.terms.end());
    }
    return v;
  }

  void Unpack(const double* p, ScenarioOutcome* o) const {
    o->cost = p[0];
    o->diverged = p[1] != 0.0;
    o->progress = p[2];
    o->terms.assign(p + 3, p + Stride());
  }

  void SendCommand(double kind, std::vector<double> x) {
    MPI_Bcast(&kind, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (kind == kCommandEvaluate) MPI_Bcast(x.data(), static_cast<int>(x.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    stats_.bytes_sent += 8.0 * static_cast<double>(1 + x.size()) * (size_ - 1);
  }

  int threads_ = 1;
  int rank_ = 0, size_ = 1;
  bool owns_mpi_ = false;
  TuningProblem* problem_ = nullptr;
  int num_scenarios_ = 0, num_terms_ = 0, num_vars_ = 0;
  std::vector<int> mine_, counts_, displacements_;
  mutable std::mutex mutex_;
  ExecutorStats stats_;
};

}  // namespace

std::unique_ptr<ScenarioExecutor> MakeMpiExecutor(int threads_per_rank) {
  return std::make_unique<MpiExecutor>(threads_per_rank);
}

}  // namespace t3tune

#endif  // T3TUNE_WITH_MPI
