#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/atomic_file_writer.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "t3tune/core/input_error.hpp"

namespace t3tune {

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(path + ": cannot create directory: " + ec.message());
  }
  tmp_ = path + ".tmp." + std::to_string(::getpid());
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (file_ == nullptr) throw InputError(path + ": cannot write: " + std::strerror(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  std::remove(tmp_.c_str());
}

void AtomicFileWriter::Fail(int err) {
  std::fclose(file_);
  file_ = nullptr;
  std::remove(tmp_.c_str());
  throw InputError(path_ + ": write failed: " + std::strerror(err));
}

void AtomicFileWriter::Write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) Fail(errno);
}

void AtomicFileWriter::Commit() {
  // ENOSPC from a full disk often shows only here, at the flush or the fsync.
  if (std::fflush(file_) != 0 || ::fsync(fileno(file_)) != 0) Fail(errno);
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0) {
    const int err = errno;
    std::remove(tmp_.c_str());
    throw InputError(path_ + ": write failed: " + std::strerror(err));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp_.c_str());
    throw InputError(path_ + ": cannot rename into place: " + why);
  }
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  AtomicFileWriter file(path);
  file.Write(contents);
  file.Commit();
}

std::string ReadFileToString(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string FormatDouble(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);  // shortest round-trip form
  return std::string(buf, res.ptr);
}

}  // namespace t3tune
