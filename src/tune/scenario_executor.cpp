#include "t3tune/tune/scenario_executor.hpp"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <mutex>

#include "mpi_executor.hpp"
#include "t3tune/core/input_error.hpp"

#include "openmp_tasks.hpp"

namespace t3tune {
namespace {

int ThreadIndex() {
#ifdef T3TUNE_WITH_OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

bool InParallelRegion() {
#ifdef T3TUNE_WITH_OPENMP
  return omp_in_parallel() != 0;
#else
  return true;  // no region to open: the tasks run in place, in order
#endif
}

int EnvInt(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atoi(v) : 0;
}

// Adds one task per scenario to the current parallel region (or runs them in place) and waits for them.
void RunScenarioTasks(TuningProblem* problem, const std::vector<double>& x, const std::vector<int>& scenarios,
                      std::vector<ScenarioOutcome>* outcomes, const std::function<bool()>& stop,
                      std::atomic<bool>* cut, std::exception_ptr* error, std::mutex* error_mutex) {
  for (size_t i = 0; i < scenarios.size(); ++i) {
    T3TUNE_OMP(omp task firstprivate(i) shared(problem, x, scenarios, outcomes, stop, cut, error, error_mutex))
    {
      if (cut->load() || stop()) {
        cut->store(true);
      } else {
        try {
          (*outcomes)[i] = problem->EvaluateScenario(x, scenarios[i], ThreadIndex());
        } catch (...) {
          std::lock_guard<std::mutex> lock(*error_mutex);
          if (!*error) *error = std::current_exception();
          cut->store(true);
        }
      }
    }
  }
  T3TUNE_OMP(omp taskwait)
}

class ThreadExecutor : public ScenarioExecutor {
 public:
  explicit ThreadExecutor(int num_threads) : threads_(num_threads) {}

  int NumThreads() const override { return threads_; }
  void Prepare(TuningProblem* problem) override {
    problem_ = problem;
    problem_->PrepareThreads(threads_);
    all_.clear();
    for (int s = 0; s < problem_->NumScenarios(); ++s) all_.push_back(s);
  }
  bool Evaluate(const std::vector<double>& x, std::vector<ScenarioOutcome>* outcomes,
                const std::function<bool()>& stop) override {
    const auto t0 = std::chrono::steady_clock::now();
    const bool done = EvaluateScenarioSubset(problem_, x, all_, threads_, outcomes, stop);
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.busy_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (done) {
      ++stats_.evaluations;
      stats_.rollouts += static_cast<long long>(all_.size());
    }
    return done;
  }
  bool AllowsConcurrentEvaluations() const override { return true; }
  ExecutorStats Stats() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }

 private:
  int threads_;
  TuningProblem* problem_ = nullptr;
  std::vector<int> all_;
  mutable std::mutex mutex_;
  ExecutorStats stats_;
};

}  // namespace

std::string ScenarioExecutor::Layout() const {
  const int p = NumProcesses(), t = NumThreads();
  return (p > 1 ? std::to_string(p) + " MPI ranks" : std::string("1 process")) + " x " + std::to_string(t) +
         (t == 1 ? " thread" : " threads");
}

bool EvaluateScenarioSubset(TuningProblem* problem, const std::vector<double>& x, const std::vector<int>& scenarios,
                            int num_threads, std::vector<ScenarioOutcome>* outcomes,
                            const std::function<bool()>& stop) {
  outcomes->assign(scenarios.size(), ScenarioOutcome{});
  std::atomic<bool> cut{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  if (InParallelRegion()) {
    RunScenarioTasks(problem, x, scenarios, outcomes, stop, &cut, &error, &error_mutex);
  } else {
    (void)num_threads;
    T3TUNE_OMP(omp parallel num_threads(num_threads))
    T3TUNE_OMP(omp single)
    RunScenarioTasks(problem, x, scenarios, outcomes, stop, &cut, &error, &error_mutex);
  }
  if (error) std::rethrow_exception(error);
  return !cut.load();
}

bool LaunchedWithSeveralRanks() {
  return EnvInt("OMPI_COMM_WORLD_SIZE") > 1 || EnvInt("PMIX_SIZE") > 1 || EnvInt("PMI_SIZE") > 1;
}

bool BuiltWithMpi() {
#ifdef T3TUNE_WITH_MPI
  return true;
#else
  return false;
#endif
}

std::unique_ptr<ScenarioExecutor> MakeThreadExecutor(int num_threads) {
#ifndef T3TUNE_WITH_OPENMP
  num_threads = 1;
#endif
  return std::make_unique<ThreadExecutor>(num_threads < 1 ? 1 : num_threads);
}

std::unique_ptr<ScenarioExecutor> MakeScenarioExecutor(int threads_per_process) {
  if (!LaunchedWithSeveralRanks()) return MakeThreadExecutor(threads_per_process);
#ifdef T3TUNE_WITH_MPI
  return MakeMpiExecutor(threads_per_process < 1 ? 1 : threads_per_process);
#else
  throw InputError(
      "started by mpirun with several ranks, but this t3tune was built without MPI (T3TUNE_WITH_MPI): every rank "
      "would run the whole job; rebuild with libopenmpi-dev installed, or run without mpirun");
#endif
}

}  // namespace t3tune
