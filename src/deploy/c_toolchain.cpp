#include "t3tune/deploy/c_toolchain.hpp"

#include <dlfcn.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace t3tune {
namespace {

std::string CommandLine(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

void RunOrThrow(const std::vector<std::string>& argv) {
  const ProgramResult r = RunProgram(argv);
  if (r.exit_code != 0) {
    throw std::runtime_error("`" + CommandLine(argv) + "` failed (exit " + std::to_string(r.exit_code) + "):\n" +
                             r.output);
  }
}

}  // namespace

ProgramResult RunProgram(const std::vector<std::string>& argv) {
  ProgramResult result;
  if (argv.empty()) return result;
  int fds[2];
  if (pipe(fds) != 0) return result;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<std::string> args = argv;  // posix_spawn wants char*, not const char*
  std::vector<char*> cargs;
  for (std::string& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, cargs[0], &actions, nullptr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    result.output = argv[0] + ": cannot start: " + std::strerror(rc);
    return result;
  }
  char buf[4096];
  while (true) {
    const ssize_t n = read(fds[0], buf, sizeof(buf));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    result.output.append(buf, static_cast<size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

CToolchain CToolchain::FromEnvironment() {
  CToolchain tc;
  if (const char* cc = std::getenv("T3TUNE_CC"); cc != nullptr && *cc != '\0') tc.cc = cc;
  return tc;
}

void CompileCObject(const CToolchain& tc, const std::string& source, const std::string& object,
                    const std::vector<std::string>& flags) {
  std::vector<std::string> argv = {tc.cc};
  const std::vector<std::string>& f = flags.empty() ? tc.cflags : flags;
  argv.insert(argv.end(), f.begin(), f.end());
  argv.insert(argv.end(), {"-fPIC", "-c", source, "-o", object});
  RunOrThrow(argv);
}

void LinkSharedObject(const CToolchain& tc, const std::vector<std::string>& objects, const std::string& output) {
  std::vector<std::string> argv = {tc.cc, "-shared", "-Wl,-Bsymbolic"};
  argv.insert(argv.end(), objects.begin(), objects.end());
  argv.insert(argv.end(), {"-o", output, "-lm"});
  RunOrThrow(argv);
}

std::vector<std::string> UndefinedSymbols(const CToolchain& tc, const std::string& object) {
  const std::vector<std::string> argv = {tc.nm, "-u", object};
  const ProgramResult r = RunProgram(argv);
  if (r.exit_code != 0) throw std::runtime_error("`" + CommandLine(argv) + "` failed:\n" + r.output);
  std::vector<std::string> symbols;
  std::istringstream in(r.output);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string type, name;
    fields >> type >> name;  // "                 U sqrt"
    if (name.empty()) continue;
    symbols.push_back(name.substr(0, name.find('@')));
  }
  return symbols;
}

ScratchDirectory::ScratchDirectory(const std::string& prefix) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (mkdtemp(tmpl.data()) == nullptr) {
    throw std::runtime_error(tmpl + ": cannot create a scratch directory: " + std::strerror(errno));
  }
  path_ = tmpl;
}

ScratchDirectory::~ScratchDirectory() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);  // best effort; a leftover temporary directory is harmless
}

SharedObject::SharedObject(const std::string& path) : path_(path) {
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) throw std::runtime_error(path + ": dlopen failed: " + dlerror());
}

SharedObject::~SharedObject() {
  if (handle_ != nullptr) dlclose(handle_);
}

void* SharedObject::Symbol(const std::string& name) const {
  dlerror();
  void* p = dlsym(handle_, name.c_str());
  if (p == nullptr) throw std::runtime_error(path_ + ": no symbol '" + name + "'");
  return p;
}

}  // namespace t3tune
