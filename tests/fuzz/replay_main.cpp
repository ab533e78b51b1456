// The corpus replay (built without T3TUNE_FUZZ): feeds every file under the given directories to the
// harness's LLVMFuzzerTestOneInput, in name order. Exit 0 when all ran and at least one read was accepted
// (the seeds include valid files); a finding aborts (the ctest fails).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    if (fs::is_directory(argv[i])) {
      for (const auto& entry : fs::directory_iterator(argv[i])) {
        if (entry.is_regular_file()) files.push_back(entry.path());
      }
    } else {
      files.push_back(argv[i]);
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR|FILE...: no input files\n", argv[0]);
    return 2;
  }
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) {
      std::fprintf(stderr, "%s: cannot read\n", file.c_str());
      return 2;
    }
    // A non-null pointer even for an empty file, as libFuzzer passes.
    static const std::uint8_t empty = 0;
    LLVMFuzzerTestOneInput(bytes.empty() ? &empty : reinterpret_cast<const std::uint8_t*>(bytes.data()),
                           bytes.size());
  }
  const t3tune::fuzz::ReadCounts& counts = t3tune::fuzz::Counts();
  std::printf("replayed %zu inputs: %ld reads accepted, %ld refused with an InputError\n", files.size(),
              counts.accepted, counts.refused);
  if (counts.accepted == 0) {
    std::fprintf(stderr, "no input was accepted: the harness or the reader refuses every seed\n");
    return 1;
  }
  return 0;
}
