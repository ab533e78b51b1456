// Distributed tuning throughput: `t3tune tune` on a 256-scenario generated spec (the case study, T = 10 s) as
// 1 process x 2 threads against mpirun -np 2 x 1 thread (target: rollouts/s within 10 %), with the bytes rank 0
// exchanges per evaluation and its idle fraction (time waiting for the other rank / session time), all read
// from the runs' session.json. The machine may be shared, so the layouts are measured interleaved: repetition
// r runs both back to back (1x2 then 2x1 on even r, the other order on odd r) and gives one ratio of their
// rates; load that drifts slowly hits both runs of a pair alike, and the median ratio over the repetitions is
// the figure. It also prints the least CPU time per rollout (user + system of all the run's processes: steadier
// than wall time on a loaded machine), and the checkpoint's size per outcome that docs/distributed.md
// projects from.
//
//   build/bench/mpi_bench                          # 5 pairs, 3 evaluations + the initial point per run
//   build/bench/mpi_bench --repeat 7 --evaluations 6 --scenarios 256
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
      static_cast<double>(fs::file_size(out + "/checkpoint.jsonl")) / static_cast<double>(m.rollouts);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5, evaluations = 3, scenarios = 256;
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
  std::vector<double> ratios;  // per repetition: 2 x 1 rate / 1 x 2 rate
  for (int r = 0; r < repeat; ++r) {
    for (size_t k = 0; k < layouts.size(); ++k) {
      const size_t l = r % 2 == 0 ? k : layouts.size() - 1 - k;
      runs[l].push_back(RunOnce(layouts[l], spec, evaluations, work));
    }
    ratios.push_back(runs[1].back().rollouts_per_second / runs[0].back().rollouts_per_second);
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  std::printf("%d scenarios (T = 10 s), %d evaluations + the initial point per run, %d interleaved pairs\n",
              scenarios, evaluations, repeat);
  std::printf("| layout | rollouts/s (median) | min - max | CPU ms per rollout (least) | bytes per evaluation | "
              "rank 0 idle (median) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::vector<double> median_rate;
  for (size_t l = 0; l < layouts.size(); ++l) {
    std::vector<double> rate, idle;
    double least_cpu = 1e300;
    for (const Measured& m : runs[l]) {
      rate.push_back(m.rollouts_per_second);
      idle.push_back(m.idle_fraction);
      least_cpu = std::min(least_cpu, m.cpu_seconds_per_rollout);
    }
    median_rate.push_back(median(rate));
    std::printf("| %d rank(s) x %d thread(s) | %.1f | %.1f - %.1f | %.2f | %.0f | %.1f %% |\n", layouts[l].ranks,
                layouts[l].threads, median(rate), *std::min_element(rate.begin(), rate.end()),
                *std::max_element(rate.begin(), rate.end()), 1e3 * least_cpu, runs[l][0].bytes_per_evaluation,
                100.0 * median(idle));
  }
  const double ratio = median(ratios);
  std::printf("2 ranks x 1 thread / 1 rank x 2 threads, per pair:");
  for (double q : ratios) std::printf(" %.3f", q);
  std::printf("\nmedian ratio %.3f (target: within 10 %%: %s)\n", ratio,
              std::abs(ratio - 1.0) <= 0.10 ? "met" : "NOT met");
  double cpu = 1e300;
  for (const auto& l : runs) {
    for (const Measured& m : l) cpu = std::min(cpu, m.cpu_seconds_per_rollout);
  }
  std::printf("per rollout: %.2f ms of one core by the wall clock (2 cores / the median 1 x 2 rate), %.2f ms of "
              "CPU time (user + system of the run's processes, setup included; least of all runs)\n",
              1e3 * 2.0 / median_rate[0], 1e3 * cpu);
  std::printf("checkpoint.jsonl: %.0f bytes per scenario outcome\n", runs[0][0].checkpoint_bytes_per_outcome);
  fs::remove_all(work);
  return 0;
}
