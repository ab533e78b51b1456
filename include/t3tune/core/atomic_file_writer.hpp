// Writing a file piece by piece, atomically: for outputs too large to build in memory first.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace t3tune {

// A file written piece by piece (memory independent of its size) and put in place only at Commit(): until
// then it is PATH.tmp.PID beside the target, removed again when the writer is destroyed without Commit.
// Every failure throws InputError("PATH: write failed: REASON") with the system's reason (ENOSPC: "No space
// left on device").
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);  // creates missing parent directories
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Write(std::string_view bytes);
  void Commit();  // flush, fsync, rename over PATH

 private:
  [[noreturn]] void Fail(int err);
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
};

}  // namespace t3tune
