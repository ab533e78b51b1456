// Starting the t3tune program (directly or under mpirun) from the command-line tests, with its output in files.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace t3tune::test {

// A fresh, empty directory under the temporary directory, private to this test process.
inline std::string FreshDir(const std::string& group, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (group + "_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Starts `argv[0]` with stdout and stderr sent to LOG_DIR/stdout.txt and LOG_DIR/stderr.txt.
inline pid_t SpawnCommand(std::vector<std::string> argv_strings, const std::string& log_dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string out = log_dir + "/stdout.txt", err = log_dir + "/stderr.txt";
    if (std::freopen(out.c_str(), "w", stdout) == nullptr || std::freopen(err.c_str(), "w", stderr) == nullptr) {
      ::_exit(127);
    }
    ::setpgid(0, 0);  // its own process group, so a test can end exactly what it started
    std::vector<char*> argv;
    for (std::string& a : argv_strings) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// The program itself.
inline pid_t Spawn(const std::vector<std::string>& args, const std::string& log_dir) {
  std::vector<std::string> argv = {T3TUNE_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return SpawnCommand(argv, log_dir);
}

// Exit status, or 128 + the signal that ended it.
inline int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

inline int RunProgram(const std::vector<std::string>& args, const std::string& log_dir) {
  return Wait(Spawn(args, log_dir));
}

// The 10 kill points of a kill test: at once, then 9 seeded uniform delays over the first 90 % of an
// uninterrupted run's `run_seconds`.
inline std::vector<double> KillPoints(double run_seconds) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> when(0.0, 0.9 * run_seconds);
  std::vector<double> delays = {0.0};
  while (delays.size() < 10) delays.push_back(when(rng));
  return delays;
}

// Starts the program with `args` (logs in `log_dir`) and SIGKILLs it `delay` seconds later. A run that
// finished before its kill point is started again, after `reset()` (which clears what a run wrote), with half
// the delay, up to 6 times. Finished: it exited on its own, or `finished()` says its final outputs exist (the
// kill landed after their last rename, while the process was ending: a race the delay cannot exclude on a
// loaded machine). Returns the last exit status: 128 + SIGKILL when the kill came first.
inline int SpawnAndKill(const std::vector<std::string>& args, const std::string& log_dir,
                        const std::function<void()>& reset, const std::function<bool()>& finished, double delay) {
  int status = 0;
  for (int attempt = 0; attempt < 6; ++attempt, delay *= 0.5) {
    reset();
    const pid_t pid = Spawn(args, log_dir);
    ::usleep(static_cast<useconds_t>(delay * 1e6));
    ::kill(pid, SIGKILL);
    status = Wait(pid);
    if (status == 128 + SIGKILL && !finished()) break;
  }
  return status;
}

// The same for a run that writes the output directory `out` (cleared with `out`.partial before each start).
inline int SpawnAndKill(const std::vector<std::string>& args, const std::string& log_dir, const std::string& out,
                        double delay) {
  return SpawnAndKill(
      args, log_dir,
      [&out] {
        std::filesystem::remove_all(out);
        std::filesystem::remove_all(out + ".partial");
      },
      [&out] { return std::filesystem::exists(out); }, delay);
}

}  // namespace t3tune::test
