// Atomic output: write to a temporary file beside the target, then rename over it, so a reader (or a crash,
// or Ctrl-C) never sees a half-written file.
#pragma once

#include <string>

namespace t3tune {

// Writes `contents` to `path` atomically; creates missing parent directories. Throws InputError naming the
// path when the location cannot be written.
void WriteFileAtomic(const std::string& path, const std::string& contents);

// Reads a whole file; throws InputError("PATH: cannot open ...") when it cannot be read.
std::string ReadFileToString(const std::string& path);

// Shortest decimal text that reads back to exactly the same double ("%.17g" trimmed when possible).
std::string FormatDouble(double v);

}  // namespace t3tune
