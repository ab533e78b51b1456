// Who runs a candidate's scenarios: the tuner and the Monte-Carlo validation hand a point x to an executor and
// get back one outcome per scenario, in scenario order. Each outcome is a pure function of (x, scenario), so
// whatever the executor spreads where (threads, processes), the outcomes, and every byte the callers write from
// them, are the same.
//
//   std::unique_ptr<ScenarioExecutor> executor = MakeScenarioExecutor(/*threads per process=*/2);
//   if (!executor->IsCoordinator()) { executor->Serve(&problem); return; }   // an MPI rank > 0
//   executor->Prepare(&problem);
//   std::vector<ScenarioOutcome> outcomes;
//   executor->Evaluate(x, &outcomes, [] { return false; });
//
// Two implementations:
// - threads (always): the scenarios as OpenMP tasks, one workspace per thread (TuningProblem::PrepareThreads).
// - MPI (builds with T3TUNE_WITH_MPI, chosen when the program runs under mpirun with more than one rank): rank 0
//   (the coordinator) broadcasts x, scenario s is simulated by rank s mod N on its OpenMP threads, and the
//   outcomes come back to rank 0 by one MPI_Gatherv. Ranks > 0 only Serve: they read the same spec themselves
//   (a shared file system), so only x travels. A failing rank ends the whole job through MPI_Abort.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "t3tune/tune/tuning_problem.hpp"

namespace t3tune {

// What one process measured while it coordinated (rank 0) or served; zero where it does not apply.
struct ExecutorStats {
  long long evaluations = 0;       // candidates evaluated (Evaluate calls that finished)
  long long rollouts = 0;          // scenarios simulated on every process, this session
  double bytes_sent = 0.0;         // by rank 0, counted once per receiving rank (broadcast of x)
  double bytes_received = 0.0;     // by rank 0 (the gathered outcomes, its own share excluded)
  double busy_seconds = 0.0;       // rank 0 inside Evaluate
  double wait_seconds = 0.0;       // rank 0 waiting for the other ranks after its own share
};

class ScenarioExecutor {
 public:
  virtual ~ScenarioExecutor() = default;

  virtual int NumProcesses() const { return 1; }
  virtual int NumThreads() const = 0;  // threads per process
  // "1 process x 2 threads", "3 MPI ranks x 1 thread"
  std::string Layout() const;

  // False on MPI ranks > 0: they call Serve instead of running the caller's job.
  virtual bool IsCoordinator() const { return true; }
  // On ranks > 0: answers the coordinator's Evaluate calls until it is destroyed (its rank 0 counterpart).
  virtual void Serve(TuningProblem* problem) { (void)problem; }

  // Once, before the first Evaluate (calls problem->PrepareThreads).
  virtual void Prepare(TuningProblem* problem) = 0;
  // Every scenario of the problem at x, outcomes[s] in scenario order. `stop` is polled before each rollout on
  // this process; returns false (outcomes unspecified) when it cut the candidate short. An exception of the
  // problem is rethrown after every rollout of the candidate has ended.
  virtual bool Evaluate(const std::vector<double>& x, std::vector<ScenarioOutcome>* outcomes,
                        const std::function<bool()>& stop) = 0;
  // Whether several tuner tasks may call Evaluate at once (independent starts in parallel on the threads).
  virtual bool AllowsConcurrentEvaluations() const = 0;

  virtual ExecutorStats Stats() const = 0;
};

// The MPI executor when the process was started by mpirun with more than one rank (and the build has MPI),
// else the thread executor. The MPI one initialises MPI and finalises it when destroyed. Throws InputError when
// started by mpirun with several ranks in a build without MPI (every rank would run the whole job).
std::unique_ptr<ScenarioExecutor> MakeScenarioExecutor(int threads_per_process);
std::unique_ptr<ScenarioExecutor> MakeThreadExecutor(int num_threads);

// True when the environment says the process is one of several ranks of an mpirun job (Open MPI or PMIx).
bool LaunchedWithSeveralRanks();
bool BuiltWithMpi();

// Shared by both executors: the given scenarios at x on up to `num_threads` threads (OpenMP tasks; inside a
// parallel region it adds tasks to it, else it opens one). outcomes[i] belongs to scenarios[i]; false when
// `stop` cut it short. Thread indices passed to the problem are 0 .. num_threads - 1.
bool EvaluateScenarioSubset(TuningProblem* problem, const std::vector<double>& x, const std::vector<int>& scenarios,
                            int num_threads, std::vector<ScenarioOutcome>* outcomes,
                            const std::function<bool()>& stop);

}  // namespace t3tune
