#include "t3tune/core/output_location.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "t3tune/core/input_error.hpp"
#include "t3tune/core/quote.hpp"

namespace t3tune {
namespace fs = std::filesystem;

namespace {

// Creates and removes a uniquely named file in `dir`; returns errno on failure, 0 on success.
int ProbeWritable(const fs::path& dir) {
  std::string probe = (dir / ".t3tune-write-probe-XXXXXX").string();
  const int fd = mkstemp(probe.data());
  if (fd < 0) return errno;
  close(fd);
  unlink(probe.c_str());
  return 0;
}

}  // namespace

void CheckOutputDirectory(const std::string& dir, const std::string& option) {
  if (dir.empty()) throw InputError(option + ": empty path");
  const std::string quoted = option + ": " + QuoteForMessage(dir, 200);
  std::error_code ec;
  const fs::path p = fs::absolute(fs::path(dir), ec);
  if (ec) throw InputError(quoted + " is not a usable path (" + ec.message() + ")");
  // The nearest existing ancestor (or the directory itself): every level below it is created later.
  fs::path existing = p;
  while (!fs::exists(existing, ec)) {
    if (existing.parent_path() == existing) throw InputError(quoted + ": no existing parent directory");
    existing = existing.parent_path();
  }
  const bool is_target = existing == p;
  const std::string ancestor = QuoteForMessage(existing.string(), 200);
  if (!fs::is_directory(existing, ec)) {
    throw InputError(is_target ? quoted + " is a file, not a directory"
                               : quoted + ": " + ancestor + " is a file, so the directory cannot be created");
  }
  if (const int err = ProbeWritable(existing)) {
    throw InputError(is_target ? quoted + " is not a writable directory (" + std::strerror(err) + ")"
                               : quoted + ": cannot create it under " + ancestor + " (" + std::strerror(err) + ")");
  }
}

void CheckOutputFile(const std::string& path, const std::string& option) {
  if (path.empty()) throw InputError(option + ": empty path");
  std::error_code ec;
  if (fs::is_directory(fs::path(path), ec)) {
    throw InputError(option + ": " + QuoteForMessage(path, 200) + " is a directory, not a file");
  }
  fs::path parent = fs::absolute(fs::path(path), ec).parent_path();
  CheckOutputDirectory(parent.string(), option);
}

}  // namespace t3tune
