// The tuner's checkpoint: an append-only record stream, so each checkpoint costs what it adds (a few records),
// not what the run has done so far. Format "t3tune-checkpoint/3", JSON Lines (one JSON object per line):
//
//   line 1   {"checksum": S1, "format": "t3tune-checkpoint/3", "identity": {...}}
//   line k   {"checksum": Sk, "elapsed_seconds": E, "record": {start, index, u, x, cost, scenario_costs,
//            num_diverged, outcomes}}     one evaluation (start -1: the initial point), in the order recorded;
//            a line without "record" only carries the elapsed wall time of a session that ended without new
//            evaluations.
//
// Each checksum is chained: S1 = fnv1a64(line 1 without "checksum"), Sk = fnv1a64(S(k-1) + line k without
// "checksum"), over the compact dump (sorted keys, doubles in shortest round-trip form, so replayed costs are
// bit-identical; non-finite scenario terms are stored as null). A record therefore cannot be edited, moved,
// removed or taken from another run's file without breaking every later sum.
//
// Reading: a last line without its '\n' is the record a kill interrupted (writes are appends of whole lines):
// it is dropped, and `valid_bytes` tells how much of the file to keep. Any complete line that does not parse or
// whose sum does not match is refused (edited or damaged), as is every record that does not fit the identity:
// u and x have one entry per identity.variables (x within their bounds), scenario_costs and outcomes one per
// identity.num_scenarios, the initial record comes first, each start's indices count 0, 1, 2, ..., start <
// identity.num_starts when given, costs are finite, num_diverged counts the diverged outcomes. Every error is
// one line "PATH:LINE: key: what" (InputError).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/core/json_node.hpp"
#include "t3tune/tune/evaluation_record.hpp"

namespace t3tune {

constexpr const char* kCheckpointFormat = "t3tune-checkpoint/3";

struct TuneCheckpoint {
  nlohmann::json identity;         // algorithm, seed, starts, aggregate, variables, problem fingerprint, ...
  double elapsed_seconds = 0.0;    // wall time of all sessions so far (the last line's)
  bool has_initial = false;
  EvaluationRecord initial;
  std::vector<std::vector<EvaluationRecord>> starts;  // starts[s][k]

  // Filled by reading: the bytes of complete, checked lines (a torn last record is beyond them), whether such a
  // record was dropped, and the last line's checksum (what the next appended line chains to).
  std::uintmax_t valid_bytes = 0;
  bool dropped_torn_record = false;
  std::string last_checksum;
};

// The lines of a checkpoint as JSON objects, unsigned: the header, then the initial record and every start's
// records in order (each with the checkpoint's elapsed_seconds). For writing whole files and for tests.
std::vector<nlohmann::json> CheckpointLines(const TuneCheckpoint& checkpoint);
// Signs the lines (the chained checksums above) and joins them, each ending in '\n'.
std::string SealCheckpointLines(std::vector<nlohmann::json> lines);
// "fnv1a64:<16 hex digits>" of the bytes of `first` followed by those of `second` (a file's contents: "").
std::string ContentChecksum(const std::string& first, const std::string& second = "");
// The same of `previous` followed by the compact dump of `line` without its "checksum" key.
std::string CheckpointLineChecksum(const std::string& previous, const nlohmann::json& line);

// The scheme on its own, for other append-only progress files: the complete lines whose chained sums match
// (the first must have "format" == `format`), a torn last line dropped. InputError("PATH:LINE: ...") for a line
// that is not a JSON object, a wrong sum or another format.
struct ChainedLines {
  std::vector<nlohmann::json> lines;
  std::uintmax_t valid_bytes = 0;
  bool dropped_torn_record = false;
  std::string last_checksum;
};
ChainedLines ReadChainedLines(const std::string& text, const std::string& path, const std::string& format);
// A scenario outcome as checkpoints store it ({cost, diverged, progress, terms}; non-finite as null).
nlohmann::json OutcomeToJson(const ScenarioOutcome& outcome);
ScenarioOutcome OutcomeFromJson(const JsonNode& node);

// Throws InputError("PATH:LINE: key: ...") for a malformed or tampered stream.
TuneCheckpoint ParseCheckpoint(const std::string& text, const std::string& path);
TuneCheckpoint ReadCheckpoint(const std::string& path);
void WriteCheckpoint(const std::string& path, const TuneCheckpoint& checkpoint);  // atomic, the whole stream

// Appends records to a checkpoint as the tuner makes them. Nothing touches the file before the first Flush;
// that one writes the header and the pending lines atomically (a new file) or, when continuing a read
// checkpoint, cuts the torn record off and appends. Every later Flush appends only its pending lines, so its
// cost does not depend on how many records the file already holds.
class CheckpointAppender {
 public:
  CheckpointAppender() = default;
  ~CheckpointAppender();
  CheckpointAppender(const CheckpointAppender&) = delete;
  CheckpointAppender& operator=(const CheckpointAppender&) = delete;

  void StartNew(const std::string& path, const nlohmann::json& identity);
  void Continue(const std::string& path, const TuneCheckpoint& read);  // `read` = ReadCheckpoint(path)
  // The same for any chained-lines file (ReadChainedLines): its header line, or what was read of it.
  void StartNewWithHeader(const std::string& path, const nlohmann::json& header);
  void Continue(const std::string& path, std::uintmax_t valid_bytes, const std::string& last_checksum);

  void Add(const EvaluationRecord& record, double elapsed_seconds);  // pending until Flush
  void AddLine(const nlohmann::json& line);                          // any line (signed here)
  bool HasPending() const { return !pending_.empty(); }
  // Appends the pending records; with none, a line with only the elapsed time when `always` (the end of a
  // session). Throws InputError("PATH: write failed: REASON").
  void Flush(double elapsed_seconds, bool always);
  std::uintmax_t bytes_written() const { return bytes_written_; }  // by this appender, header included

 private:
  void Append(const std::string& bytes);
  std::string path_, checksum_, pending_;
  bool new_file_ = false;  // StartNew: the header is pending, the file not yet written
  std::uintmax_t keep_bytes_ = 0;
  bool cut_ = false;       // Continue: the torn tail is still to be cut off
  std::FILE* file_ = nullptr;
  std::uintmax_t bytes_written_ = 0;
};

// The first key where two identities differ ("algorithm", "variables", "problem", ...), or "" when equal.
std::string FirstIdentityDifference(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace t3tune
