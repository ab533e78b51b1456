// Tuning checkpoint reader (ReadCheckpoint, tune/tune_checkpoint.hpp). Nearly every mutation breaks a line's
// checksum, which would stop the fuzzer at the first check; so each input is read twice: as it is, and with its
// lines re-signed (as a deliberate editor would), which reaches the per-record checks.
#include "fuzz_support.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  const std::string& path = fuzz::WriteMemoryFile(data, size);
  fuzz::ExpectInputErrorOnly("checkpoint", [&] { ReadCheckpoint(path); });
  fuzz::ExpectInputErrorOnly("checkpoint", [&] {
    const std::string text = ReadFileToString(path);
    std::vector<nlohmann::json> lines;
    for (size_t pos = 0; pos < text.size();) {
      const size_t end = text.find('\n', pos);
      if (end == std::string::npos) break;
      lines.push_back(ParseJsonText(text.substr(pos, end - pos), "line"));
      if (!lines.back().is_object()) return;
      pos = end + 1;
    }
    const TuneCheckpoint checkpoint = ParseCheckpoint(SealCheckpointLines(lines), "resealed");
    SealCheckpointLines(CheckpointLines(checkpoint));  // what the next WriteCheckpoint does
  });
  return 0;
}
