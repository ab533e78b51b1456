// Tuning checkpoint reader (ReadCheckpoint, tune/tune_checkpoint.hpp). Nearly every mutation breaks the
// checksum, which would stop the fuzzer at the first check; so each input is read twice: as it is, and with
// its checksum recomputed (as a deliberate editor would), which reaches the per-record checks. Both reads
// start from one parse of the bytes: ReadCheckpoint(path) is CheckpointFromJson(ReadJsonFile(path), path).
#include "fuzz_support.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  const std::string& path = fuzz::WriteMemoryFile(data, size);
  nlohmann::json j;
  fuzz::ExpectInputErrorOnly("checkpoint", [&] {
    j = ReadJsonFile(path);
    CheckpointFromJson(j, path);
  });
  if (!j.is_object()) return 0;  // not JSON (refused above), or not an object: nothing to reseal
  fuzz::ExpectInputErrorOnly("checkpoint", [&] {
    j["checksum"] = CheckpointChecksum(j);
    const TuneCheckpoint checkpoint = CheckpointFromJson(j, "resealed");
    CheckpointToJson(checkpoint);  // what the next WriteCheckpoint serialises (its checksum dumps it all)
  });
  return 0;
}
