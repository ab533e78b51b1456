// Distributed tuning throughput: `t3tune tune` on a 256-scenario generated spec (the case study, T = 10 s) as
// 1 process x 2 threads against mpirun -np 2 x 1 thread (target: rollouts/s within 10 %), with the bytes rank 0
// exchanges per evaluation and its idle fraction (time waiting for the other rank / session time), all read
// from the runs' session.json. Layouts alternate (1x2, 2x1, 1x2, ...) and the table keeps the fastest run of
// each (the least disturbed on a shared machine) and shows the slowest, and the least CPU time per rollout (user
// + system of all the run's processes: steadier than wall time on a loaded machine). It also prints the
// per-rollout cost (core-seconds) and the checkpoint's size per outcome that docs/distributed.md projects from.
//
//   build/bench/mpi_bench                          # 3 runs per layout, 3 evaluations + the initial point each
//   build/bench/mpi_bench --repeat 5 --evaluations 6 --scenarios 256
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/json_file.hpp"

namespace {

namespace fs = std::filesystem;

struct Layout {
  int ranks, threads;
};

struct Measured {
  double rollouts_per_second = 0.0, bytes_per_evaluation = 0.0, idle_fraction = 0.0, seconds = 0.0;
  double cpu_seconds_per_rollout = 0.0;  // user + system of every process of the run (setup included)
  double checkpoint_bytes_per_outcome = 0.0;
  long long rollouts = 0;
};

double ChildrenCpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int Run(std::vector<std::string> argv, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (std::freopen(log.c_str(), "w", stdout) == nullptr || std::freopen(log.c_str(), "a", stderr) == nullptr) {
      ::_exit(127);
    }
    std::vector<char*> a;
    for (std::string& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

Measured RunOnce(const Layout& l, const std::string& spec, int evaluations, const std::string& work) {
  const std::string out = work + "/np" + std::to_string(l.ranks) + "_t" + std::to_string(l.threads);
  fs::remove_all(out);
  std::vector<std::string> argv;
  if (l.ranks > 1) {
#ifdef T3TUNE_MPIEXEC
    argv = {T3TUNE_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", std::to_string(l.ranks)};
#endif
  }
  argv.insert(argv.end(), {T3TUNE_BINARY, "tune", "--spec", spec, "--out", out, "--threads",
                           std::to_string(l.threads), "--max-evaluations", std::to_string(evaluations), "--quiet"});
  const double cpu0 = ChildrenCpuSeconds();
  if (Run(argv, work + "/log.txt") != 0) {
    std::fprintf(stderr, "mpi_bench: the run failed:\n%s\n", t3tune::ReadFileToString(work + "/log.txt").c_str());
    std::exit(1);
  }
  const nlohmann::json s = t3tune::ReadJsonFile(out + "/session.json");
  const int evals = t3tune::ReadJsonFile(out + "/summary.json").at("evaluations").get<int>();
  Measured m;
  m.seconds = s.at("session_seconds").get<double>();
  m.rollouts = s.at("rollouts").get<long long>();
  m.rollouts_per_second = static_cast<double>(m.rollouts) / m.seconds;
  m.bytes_per_evaluation = (s.at("bytes_sent").get<double>() + s.at("bytes_received").get<double>()) / evals;
  m.idle_fraction = s.at("coordinator_wait_seconds").get<double>() / m.seconds;
  m.cpu_seconds_per_rollout = (ChildrenCpuSeconds() - cpu0) / static_cast<double>(m.rollouts);
  m.checkpoint_bytes_per_outcome =
      static_cast<double>(fs::file_size(out + "/checkpoint.json")) / static_cast<double>(m.rollouts);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3, evaluations = 3, scenarios = 256;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--repeat") == 0) repeat = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--evaluations") == 0) evaluations = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--scenarios") == 0) scenarios = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: mpi_bench [--repeat N] [--evaluations N] [--scenarios N]\n");
      return 2;
    }
  }
#ifndef T3TUNE_MPIEXEC
  std::fprintf(stderr, "mpi_bench: built without MPI (T3TUNE_WITH_MPI); nothing to compare\n");
  return 0;
#endif
  const std::string work = (fs::temp_directory_path() / ("t3tune_mpi_bench_" + std::to_string(::getpid()))).string();
  fs::create_directories(work);
  // The case study's 14 gains of tuning/paper.yaml would only add optimiser time; 3 gains keep the bench about
  // the rollouts. The ensemble: generated initial errors and noise, T = 10 s.
  const std::string spec = work + "/spec.yaml";
  t3tune::WriteFileAtomic(spec, "variables: [q0, eta, l11]\n"
                                "objective: {w_rmse: 1.0, w_energy: 0.05}\n"
                                "scenarios:\n"
                                "  base: {t_final: 10.0}\n"
                                "  generate:\n"
                                "    count: " + std::to_string(scenarios) + "\n"
                                "    seed: 3\n"
                                "    initial_error: {uniform: [[-1.5, 1.5], [-0.5, 0.5], [-1.5, 1.5]]}\n"
                                "    process_noise.variance: {uniform: [0, 0.05]}\n"
                                "    process_noise.seed: {integer: [1, 1000000]}\n"
                                "algorithm: SBPLX\n");
  const std::vector<Layout> layouts = {{1, 2}, {2, 1}};
  std::vector<std::vector<Measured>> runs(layouts.size());
  for (int r = 0; r < repeat; ++r) {
    for (size_t l = 0; l < layouts.size(); ++l) runs[l].push_back(RunOnce(layouts[l], spec, evaluations, work));
  }
  std::printf("%d scenarios (T = 10 s), %d evaluations + the initial point per run, fastest / slowest of %d runs\n",
              scenarios, evaluations, repeat);
  std::printf("| layout | rollouts/s (fastest) | rollouts/s (slowest) | CPU ms per rollout (least) | bytes per "
              "evaluation | rank 0 idle |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::vector<Measured> best;
  for (size_t l = 0; l < layouts.size(); ++l) {
    const auto by_rate = [](const Measured& a, const Measured& b) { return a.rollouts_per_second < b.rollouts_per_second; };
    const Measured fast = *std::max_element(runs[l].begin(), runs[l].end(), by_rate);
    const Measured slow = *std::min_element(runs[l].begin(), runs[l].end(), by_rate);
    best.push_back(fast);
    double least_cpu = 1e300;
    for (const Measured& m : runs[l]) least_cpu = std::min(least_cpu, m.cpu_seconds_per_rollout);
    std::printf("| %d rank(s) x %d thread(s) | %.1f | %.1f | %.2f | %.0f | %.1f %% |\n", layouts[l].ranks,
                layouts[l].threads, fast.rollouts_per_second, slow.rollouts_per_second, 1e3 * least_cpu,
                fast.bytes_per_evaluation, 100.0 * fast.idle_fraction);
  }
  const double ratio = best[1].rollouts_per_second / best[0].rollouts_per_second;
  std::printf("2 ranks x 1 thread / 1 rank x 2 threads: %.3f (target: within 10 %%: %s)\n", ratio,
              std::abs(ratio - 1.0) <= 0.10 ? "met" : "NOT met");
  double cpu = 1e300;
  for (const auto& l : runs) {
    for (const Measured& m : l) cpu = std::min(cpu, m.cpu_seconds_per_rollout);
  }
  std::printf("per rollout: %.2f ms of one core by the wall clock (2 cores / the fastest 1 x 2 rate), %.2f ms of "
              "CPU time (user + system of the run's processes, setup included; least of all runs)\n",
              1e3 * 2.0 / best[0].rollouts_per_second, 1e3 * cpu);
  std::printf("checkpoint.json: %.0f bytes per scenario outcome\n", best[0].checkpoint_bytes_per_outcome);
  fs::remove_all(work);
  return 0;
}
