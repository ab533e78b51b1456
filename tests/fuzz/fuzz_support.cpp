#include "fuzz_support.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace t3tune::fuzz {

std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

const std::string& WriteMemoryFile(const std::uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("t3tune-fuzz-input", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  if (fd < 0 || ftruncate(fd, 0) != 0) Finding("harness", "memfd_create / ftruncate failed");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    if (n <= 0) Finding("harness", "pwrite to the memfd failed");
    done += static_cast<std::size_t>(n);
  }
  return path;
}

ReadCounts& Counts() {
  static ReadCounts counts;
  return counts;
}

void Finding(const char* reader, const char* what) {
  std::fprintf(stderr, "t3tune fuzz finding (%s): not an InputError: %s\n", reader, what);
  std::abort();
}

}  // namespace t3tune::fuzz
