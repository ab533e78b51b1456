// Argument checks shared by every command, so an option means the same everywhere and fails with the same
// one-line message (exit 2) before any work starts.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace t3tune::app {

// At most this many threads per hardware thread: more only adds scheduling overhead, and very large
// counts make OpenMP fail to create its threads.
constexpr int kMaxThreadsPerCore = 4;

// Adds "--threads N" storing into *threads: a whole number, 0 = all cores (std::thread::hardware_concurrency),
// at most kMaxThreadsPerCore x the cores. The value stored is always >= 1 (0 is replaced by the core count).
CLI::Option* AddThreadsOption(CLI::App* cmd, int* threads, const std::string& what);

// The thread count text -> a count >= 1 (0 -> all cores); throws InputError("--threads: ...") otherwise.
int ResolveThreadCount(const std::string& text);

}  // namespace t3tune::app
