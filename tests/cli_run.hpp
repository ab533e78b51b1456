// Running the t3tune program from a test: argv in, exit status and the captured stdout / stderr out.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace t3tune::testing {

struct ProgramRun {
  int status = -1;  // exit status, or 128 + signal
  std::string out, err;
};

inline std::string ReadWhole(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs T3TUNE_BINARY with `args`; stdout and stderr go through files in `log_dir` (which must exist and is
// where nothing else of the test lives, so the caller can check what the program wrote elsewhere).
inline ProgramRun RunT3tune(const std::vector<std::string>& args, const std::string& log_dir) {
  const std::string out = log_dir + "/stdout.txt", err = log_dir + "/stderr.txt";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (std::freopen(out.c_str(), "w", stdout) == nullptr || std::freopen(err.c_str(), "w", stderr) == nullptr) {
      ::_exit(127);
    }
    std::vector<std::string> copy = args;
    std::string binary = T3TUNE_BINARY;
    std::vector<char*> argv{binary.data()};
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ProgramRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  r.out = ReadWhole(out);
  r.err = ReadWhole(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Every path under `dir`, relative and sorted: what a refused command must leave unchanged.
inline std::vector<std::string> ListTree(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace t3tune::testing
