// Tuning checkpoint reader (ReadCheckpoint, tune/tune_checkpoint.hpp): the checkpoint.jsonl stream, format
// t3tune-checkpoint/3 (one JSON object per line, chained checksums, a torn last line dropped). Nearly every
// mutation breaks a line's checksum, which would stop the fuzzer at the first check; so each input is read twice:
// as it is, and with its complete lines re-signed (as a deliberate editor would) and its torn tail kept, which
// reaches the per-record checks and the torn-line handling behind valid sums. An accepted stream must be of the
// current format (inputs of the former whole-document format /2 are in the corpus and must be refused), report
// the bytes of its complete lines and whether a torn tail was dropped, and read back to the same lines once
// written again (what a resumed run's WriteCheckpoint or appender does).
#include "fuzz_support.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"

namespace {

using namespace t3tune;

std::string Dump(const std::vector<nlohmann::json>& lines) {
  std::string text;
  for (const nlohmann::json& line : lines) text += line.dump() + "\n";
  return text;
}

void CheckAccepted(const std::string& text, const TuneCheckpoint& checkpoint) {
  const size_t complete = text.rfind('\n') + 1;  // the bytes up to the last '\n' (0 when there is none)
  if (checkpoint.valid_bytes != complete) fuzz::Finding("checkpoint", "valid_bytes is not the end of the last complete line");
  if (checkpoint.dropped_torn_record != (complete < text.size())) {
    fuzz::Finding("checkpoint", "dropped_torn_record does not say whether bytes follow the last complete line");
  }
  const nlohmann::json header = ParseJsonText(text.substr(0, text.find('\n')), "header");
  if (!header.is_object() || header.value("format", nlohmann::json()) != kCheckpointFormat) {
    fuzz::Finding("checkpoint", "a stream not of the current format was accepted");
  }
  const std::vector<nlohmann::json> lines = CheckpointLines(checkpoint);
  TuneCheckpoint again;
  try {
    again = ParseCheckpoint(SealCheckpointLines(lines), "rewritten");
  } catch (const InputError& e) {
    fuzz::Finding("checkpoint", (std::string("an accepted checkpoint, written again, is refused: ") + e.what()).c_str());
  }
  if (Dump(CheckpointLines(again)) != Dump(lines)) fuzz::Finding("checkpoint", "an accepted checkpoint does not read back");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  const std::string& path = fuzz::WriteMemoryFile(data, size);
  fuzz::ExpectInputErrorOnly("checkpoint", [&] { CheckAccepted(text, ReadCheckpoint(path)); });

  std::vector<nlohmann::json> lines;
  size_t pos = 0;
  for (size_t end; (end = text.find('\n', pos)) != std::string::npos; pos = end + 1) {
    try {
      lines.push_back(ParseJsonText(text.substr(pos, end - pos), "line"));
    } catch (const InputError&) {
      return 0;  // not JSON: the direct read refused it already
    }
    if (!lines.back().is_object()) return 0;  // only an object can carry a checksum
  }
  fuzz::ExpectInputErrorOnly("checkpoint", [&] {
    const std::string resealed = SealCheckpointLines(lines) + text.substr(pos);
    CheckAccepted(resealed, ParseCheckpoint(resealed, "resealed"));
  });
  return 0;
}
