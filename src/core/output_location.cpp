#include "t3tune/core/output_location.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <sys/file.h>
#include <sys/stat.h>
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

// The inode `path` names (opened with `open_flags`), locked exclusively without waiting; -1 when another
// process holds it. Retries when the path was renamed or removed between open and flock, so the lock is on
// what the path names now.
int LockInode(const std::string& path, int open_flags, const std::string& what) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path.c_str(), open_flags | O_CLOEXEC, 0666);
    if (fd < 0) throw InputError(what + ": cannot open (" + std::strerror(errno) + ")");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK) return -1;
      throw InputError(what + ": cannot lock (" + std::strerror(err) + ")");
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      return fd;
    }
    ::close(fd);
  }
  throw InputError(what + ": keeps being renamed while locking it");
}

int LockDirectory(const std::string& dir, const std::string& what) {
  return LockInode(dir, O_RDONLY | O_DIRECTORY, what);
}

std::string InUseMessage(const std::string& option, const std::string& path) {
  return option + ": " + QuoteForMessage(path, 200) + " is in use by another t3tune run";
}

// Creates the parent directories of `path` (the output's location was checked already).
void CreateParent(const fs::path& path, const std::string& option) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) {
    throw InputError(option + ": " + QuoteForMessage(path.string(), 200) + ": cannot create its parent: " + ec.message());
  }
}

// A directory cannot replace a file nor a file a directory: refused (before any rename of the set).
void CheckReplaceable(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::exists(to, ec)) return;
  const bool from_dir = fs::is_directory(from, ec), to_dir = fs::is_directory(to, ec);
  if (from_dir != to_dir) {
    throw InputError(to.string() + (to_dir ? ": is a directory, so the file cannot be put in its place"
                                           : ": is a file, so the directory cannot be put in its place"));
  }
}

// Renames `from` over `to`; a directory `to` is exchanged with `from` and the old one then removed, so `to`
// names the old or the new directory at every instant.
void RenameOver(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (fs::is_directory(to, ec) && fs::is_directory(from, ec)) {
    if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(from, ec);  // now the old directory
      return;
    }
    fs::remove_all(to, ec);  // no exchange on this file system: the old one goes first
  }
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    throw InputError(to.string() + ": cannot rename into place: " + std::strerror(errno));
  }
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

OutputDirectory::OutputDirectory(const std::string& dir, const std::string& option, bool keep_leftover)
    : option_(option) {
  CheckOutputDirectory(dir, option);
  fs::path p = fs::path(dir).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "out/" -> "out"
  dir_ = p.string();
  staging_ = dir_ + ".partial";
  const std::string in_use = InUseMessage(option, dir_);
  CreateParent(p, option);
  std::error_code ec;
  if (fs::is_directory(p, ec)) {
    const int fd = LockDirectory(dir_, option + ": " + QuoteForMessage(dir_, 200));
    if (fd < 0) throw InputError(in_use);
    lock_fds_.push_back(fd);
  }
  const bool leftover = fs::exists(staging_, ec);
  if (leftover && !fs::is_directory(staging_, ec)) {
    throw InputError(option + ": " + QuoteForMessage(staging_, 200) + " is a file; remove it");
  }
  if (!leftover && ::mkdir(staging_.c_str(), 0777) != 0 && errno != EEXIST) {
    throw InputError(option + ": " + QuoteForMessage(staging_, 200) + ": cannot create (" + std::strerror(errno) + ")");
  }
  const int fd = LockDirectory(staging_, option + ": " + QuoteForMessage(staging_, 200));
  if (fd < 0) throw InputError(in_use);
  lock_fds_.push_back(fd);
  if (leftover && !keep_leftover) {  // what a killed run left: not ours to continue
    for (const fs::directory_entry& e : fs::directory_iterator(staging_, ec)) fs::remove_all(e.path(), ec);
  }
}

OutputDirectory::~OutputDirectory() {
  std::error_code ec;
  if (!committed_ && !keep_on_failure_) fs::remove_all(staging_, ec);
  for (int fd : lock_fds_) ::close(fd);
}

std::string OutputDirectory::FinalName(const std::string& staged_path) const {
  if (staged_path.compare(0, staging_.size(), staging_) != 0) return staged_path;
  return dir_ + staged_path.substr(staging_.size());
}

void OutputDirectory::Commit() {
  std::error_code ec;
  if (!fs::exists(dir_, ec)) {
    RenameOver(staging_, dir_);
  } else {
    // Only the entries the run wrote replace their namesakes; then the (empty) staging directory goes.
    std::vector<fs::path> entries;
    for (const fs::directory_entry& e : fs::directory_iterator(staging_, ec)) entries.push_back(e.path());
    for (const fs::path& e : entries) CheckReplaceable(e, fs::path(dir_) / e.filename());
    for (const fs::path& e : entries) RenameOver(e, fs::path(dir_) / e.filename());
    fs::remove(staging_, ec);
  }
  committed_ = true;
}

OutputFileLock::OutputFileLock(const std::string& path, const std::string& option) {
  CheckOutputFile(path, option);
  lock_path_ = path + ".lock";
  CreateParent(fs::path(lock_path_), option);
  fd_ = LockInode(lock_path_, O_RDWR | O_CREAT, option + ": " + QuoteForMessage(lock_path_, 200));
  if (fd_ < 0) throw InputError(InUseMessage(option, path));
}

OutputFileLock::~OutputFileLock() {
  // Removed while still held: a run that opened it meanwhile finds the name gone and locks a new file.
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

OutputFiles::~OutputFiles() {
  if (committed_) return;
  for (const auto& [staged, final_path] : staged_) std::remove(staged.c_str());
}

std::string OutputFiles::Stage(const std::string& final_path) {
  staged_.emplace_back(final_path + ".partial", final_path);
  return staged_.back().first;
}

void OutputFiles::Commit() {
  for (const auto& [staged, final_path] : staged_) CheckReplaceable(staged, final_path);
  for (const auto& [staged, final_path] : staged_) {
    std::error_code ec;
    if (fs::exists(staged, ec)) RenameOver(staged, final_path);
  }
  committed_ = true;
}

}  // namespace t3tune
