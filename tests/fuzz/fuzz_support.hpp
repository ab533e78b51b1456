// Shared by the reader fuzz harnesses (tests/fuzz/*_fuzz.cpp; docs/reliability.md#fuzzing).
//
// A harness feeds bytes to one reader. A refusal (t3tune::InputError) is the reader working; any other
// exception, a crash or a sanitizer report is a finding. Each harness defines LLVMFuzzerTestOneInput: with
// T3TUNE_FUZZ it is linked with libFuzzer, otherwise with replay_main.cpp, which feeds it every file of a
// corpus directory (the ctest regression layer).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace t3tune::fuzz {

// The bytes as a string (readers that take text).
std::string Text(const std::uint8_t* data, std::size_t size);

// For readers that take a path: the bytes written to one in-memory file (memfd) of this process, rewritten
// on each call; returns its path (/proc/self/fd/N).
const std::string& WriteMemoryFile(const std::uint8_t* data, std::size_t size);

// Runs `read`; swallows InputError, aborts with the message on any other exception.
template <class Read>
void ExpectInputErrorOnly(const char* reader, Read&& read);

[[noreturn]] void Finding(const char* reader, const char* what);

// How many reads ExpectInputErrorOnly saw succeed / refused (the replay reports them and requires at least
// one accepted seed, so a harness whose reader refuses everything does not pass silently).
struct ReadCounts {
  long accepted = 0;
  long refused = 0;
};
ReadCounts& Counts();

}  // namespace t3tune::fuzz

#include <exception>

#include "t3tune/core/input_error.hpp"

template <class Read>
void t3tune::fuzz::ExpectInputErrorOnly(const char* reader, Read&& read) {
  try {
    read();
    ++Counts().accepted;
  } catch (const t3tune::InputError&) {
    // the reader refused the input with a message: the expected outcome for malformed bytes
    ++Counts().refused;
  } catch (const std::exception& e) {
    Finding(reader, e.what());
  } catch (...) {
    Finding(reader, "an exception not derived from std::exception");
  }
}
