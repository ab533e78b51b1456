// Tuning checkpoint reader (ReadCheckpoint, tune/tune_checkpoint.hpp). Nearly every mutation breaks the
// checksum, which would stop the fuzzer at the first check; so each input is read twice: as it is, and with
// its checksum recomputed (as a deliberate editor would), which reaches the per-record checks.
#include "fuzz_support.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  const std::string& path = fuzz::WriteMemoryFile(data, size);
  fuzz::ExpectInputErrorOnly("checkpoint", [&] { ReadCheckpoint(path); });
  fuzz::ExpectInputErrorOnly("checkpoint", [&] {
    nlohmann::json j = ReadJsonFile(path);
    if (!j.is_object()) return;
    j["checksum"] = CheckpointChecksum(j);
    const TuneCheckpoint checkpoint = CheckpointFromJson(j, "resealed");
    CheckpointToJson(checkpoint).dump();  // what the next WriteCheckpoint does
  });
  return 0;
}
