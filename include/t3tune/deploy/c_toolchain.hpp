// The system's C toolchain, driven without a shell: compile generated code, list the symbols an object needs,
// load a shared object. Used to check generated code the way a deployment would build it (tests, benchmarks,
// `t3tune export --verify`).
//
//   CToolchain tc = CToolchain::FromEnvironment();      // cc (or $T3TUNE_CC), -std=c99 -pedantic -Wall ...
//   ScratchDirectory dir("t3tune-c");
//   CompileCObject(tc, dir.path() + "/ctrl.c", dir.path() + "/ctrl.o");   // std::runtime_error with the log
//   std::vector<std::string> needs = UndefinedSymbols(tc, dir.path() + "/ctrl.o");   // "sqrt", "exp", ...
//
// Linux/POSIX only (posix_spawn, dlopen; dlopen lives in glibc's libc since 2.34).
#pragma once

#include <string>
#include <vector>

namespace t3tune {

struct ProgramResult {
  int exit_code = -1;  // -1 when the program could not be started or was killed
  std::string output;  // standard output and standard error, interleaved
};

// Runs argv[0] (looked up on PATH) with the given arguments; no shell, so no argument is ever interpreted.
ProgramResult RunProgram(const std::vector<std::string>& argv);

struct CToolchain {
  std::string cc = "cc";
  std::string nm = "nm";
  // The flags every generated file must pass (docs/deploy.md / issue 6), plus optimisation.
  std::vector<std::string> cflags = {"-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"};

  // cc, or the compiler named by $T3TUNE_CC.
  static CToolchain FromEnvironment();
};

// `cc FLAGS -fPIC -c source -o object`; throws std::runtime_error holding the command and the compiler's
// output when it fails. `flags` replaces toolchain.cflags when not empty.
void CompileCObject(const CToolchain& toolchain, const std::string& source, const std::string& object,
                    const std::vector<std::string>& flags = {});
// `cc -shared objects -o output -lm`; throws std::runtime_error on failure.
void LinkSharedObject(const CToolchain& toolchain, const std::vector<std::string>& objects,
                      const std::string& output);
// The undefined symbols of an object file (`nm -u`), without versions ("sqrt@GLIBC_2.2.5" -> "sqrt").
std::vector<std::string> UndefinedSymbols(const CToolchain& toolchain, const std::string& object);

// A private directory under the system's temporary directory, removed (with its contents) on destruction.
class ScratchDirectory {
 public:
  explicit ScratchDirectory(const std::string& prefix);
  ~ScratchDirectory();
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// dlopen(RTLD_NOW | RTLD_LOCAL) of one shared object; dlclose on destruction.
class SharedObject {
 public:
  explicit SharedObject(const std::string& path);  // std::runtime_error with dlerror() on failure
  ~SharedObject();
  SharedObject(const SharedObject&) = delete;
  SharedObject& operator=(const SharedObject&) = delete;
  // The address of a symbol; std::runtime_error when it is absent.
  void* Symbol(const std::string& name) const;

 private:
  void* handle_ = nullptr;
  std::string path_;
};

}  // namespace t3tune
