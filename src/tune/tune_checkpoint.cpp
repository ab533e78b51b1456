#include "t3tune/tune/tune_checkpoint.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>

#include <unistd.h>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/core/json_node.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tune_limits.hpp"

namespace t3tune {
namespace {

// JSON has no NaN or infinity; nlohmann writes them as null, and null reads back as NaN.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json Numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double d : v) a.push_back(Number(d));
  return a;
}

nlohmann::json RecordToJson(const EvaluationRecord& r) {
  nlohmann::json outcomes = nlohmann::json::array();
  for (const ScenarioOutcome& o : r.outcomes) outcomes.push_back(OutcomeToJson(o));
  return {{"start", r.start},
          {"index", r.index_in_start},
          {"u", Numbers(r.u)},
          {"x", Numbers(r.x)},
          {"cost", Number(r.cost)},
          {"scenario_costs", Numbers(r.scenario_costs)},
          {"num_diverged", r.num_diverged},
          {"outcomes", outcomes}};
}

// What every record must match: the run's variables (with their bounds) and its number of scenarios, read
// from the checkpoint's own identity (which the tuner then compares with the run's).
struct RecordShape {
  std::vector<double> lower, upper;
  size_t num_scenarios = 0;
};

RecordShape ShapeFromIdentity(const JsonNode& identity) {
  RecordShape shape;
  const JsonNode vars = identity.Get("variables");
  if (vars.Size() == 0) vars.Fail("expected a non-empty array");
  for (size_t i = 0; i < vars.Size(); ++i) {
    const JsonNode v = vars.Element(i);
    shape.lower.push_back(v.Get("lower").NumberOrNaN());
    shape.upper.push_back(v.Get("upper").NumberOrNaN());
    if (!(shape.lower.back() <= shape.upper.back())) v.Get("lower").Fail("expected finite bounds, lower <= upper");
  }
  shape.num_scenarios = static_cast<size_t>(identity.Get("num_scenarios").Integer(1, std::numeric_limits<int>::max()));
  return shape;
}

int Int(const JsonNode& n) {
  return static_cast<int>(n.Integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

EvaluationRecord RecordFromJson(const JsonNode& n, const RecordShape& shape, int start, int index) {
  EvaluationRecord r;
  r.start = Int(n.Get("start"));
  r.index_in_start = Int(n.Get("index"));
  r.u = n.Get("u").NumbersOrNaN();
  r.x = n.Get("x").NumbersOrNaN();
  r.cost = n.Get("cost").NumberOrNaN();
  r.scenario_costs = n.Get("scenario_costs").NumbersOrNaN();
  r.num_diverged = Int(n.Get("num_diverged"));
  const JsonNode outs = n.Get("outcomes");
  for (size_t i = 0; i < outs.Size(); ++i) r.outcomes.push_back(OutcomeFromJson(outs.Element(i)));
  // Everything later code indexes by variable or by scenario is checked here, so a short array is a message,
  // not a read past the end.
  const auto expect_size = [&](const char* key, size_t got, size_t want, const char* of) {
    if (got != want) {
      n.Get(key).Fail("expected " + std::to_string(want) + " entries (one per " + of + "), got " + std::to_string(got));
    }
  };
  expect_size("u", r.u.size(), shape.lower.size(), "variable");
  expect_size("x", r.x.size(), shape.lower.size(), "variable");
  expect_size("scenario_costs", r.scenario_costs.size(), shape.num_scenarios, "scenario");
  expect_size("outcomes", r.outcomes.size(), shape.num_scenarios, "scenario");
  if (r.start != start) n.Get("start").Fail("expected " + std::to_string(start));
  if (r.index_in_start != index) n.Get("index").Fail("expected " + std::to_string(index));
  if (!std::isfinite(r.cost)) n.Get("cost").Fail("expected a finite number");
  for (size_t i = 0; i < r.x.size(); ++i) {
    if (!(r.x[i] >= shape.lower[i] && r.x[i] <= shape.upper[i])) {
      n.Get("x").Element(i).Fail(FormatDouble(r.x[i]) + " outside the variable's bounds [" +
                                 FormatDouble(shape.lower[i]) + ", " + FormatDouble(shape.upper[i]) + "]");
    }
  }
  for (size_t i = 0; i < r.scenario_costs.size(); ++i) {
    if (!std::isfinite(r.scenario_costs[i])) n.Get("scenario_costs").Element(i).Fail("expected a finite number");
  }
  int diverged = 0;
  for (const ScenarioOutcome& o : r.outcomes) diverged += o.diverged ? 1 : 0;
  if (r.num_diverged != diverged) {
    n.Get("num_diverged").Fail("expected " + std::to_string(diverged) + " (the diverged outcomes)");
  }
  return r;
}

}  // namespace

std::string ContentChecksum(const std::string& first, const std::string& second) {
  // FNV-1a, 64 bit: not a defence against forgery, a check that the bytes are the ones written.
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : first) h = (h ^ c) * 1099511628211ull;
  for (const unsigned char c : second) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, h);
  return std::string("fnv1a64:") + hex;
}

std::string CheckpointLineChecksum(const std::string& previous, const nlohmann::json& line) {
  nlohmann::json body = line;
  if (body.is_object()) body.erase("checksum");
  // The previous line's sum and this line's compact dump: objects dump with sorted keys and doubles in
  // shortest round-trip form, so the text (and the sum) is the same after a read.
  return ContentChecksum(previous, body.dump());
}

namespace {

nlohmann::json HeaderLine(const nlohmann::json& identity) {
  return {{"format", kCheckpointFormat}, {"identity", identity}};
}

nlohmann::json RecordLine(const EvaluationRecord& r, double elapsed_seconds) {
  return {{"elapsed_seconds", elapsed_seconds}, {"record", RecordToJson(r)}};
}

// Signs `line` after `*previous` and returns its text with the '\n'.
std::string SealLine(nlohmann::json line, std::string* previous) {
  *previous = CheckpointLineChecksum(*previous, line);
  line["checksum"] = *previous;
  return line.dump() + "\n";
}

}  // namespace

std::vector<nlohmann::json> CheckpointLines(const TuneCheckpoint& c) {
  std::vector<nlohmann::json> lines = {HeaderLine(c.identity)};
  if (c.has_initial) lines.push_back(RecordLine(c.initial, c.elapsed_seconds));
  for (const auto& records : c.starts) {
    for (const EvaluationRecord& r : records) lines.push_back(RecordLine(r, c.elapsed_seconds));
  }
  if (lines.size() == 1) lines.push_back({{"elapsed_seconds", c.elapsed_seconds}});
  return lines;
}

std::string SealCheckpointLines(std::vector<nlohmann::json> lines) {
  std::string text, sum;
  for (nlohmann::json& line : lines) text += SealLine(std::move(line), &sum);
  return text;
}

ChainedLines ReadChainedLines(const std::string& text, const std::string& path, const std::string& format) {
  ChainedLines out;
  std::string sum;
  size_t pos = 0;
  for (long line_no = 1; pos < text.size(); ++line_no) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) {  // torn by a kill while appending: never acknowledged, dropped
      if (line_no == 1) throw InputError::AtLine(path, 1, "incomplete header; rerun without --resume");
      out.dropped_torn_record = true;
      break;
    }
    const std::string where = path + ":" + std::to_string(line_no);
    nlohmann::json j;
    try {
      j = ParseJsonText(text.substr(pos, end - pos), where);
    } catch (const InputError& e) {
      // ParseJsonText names the text WHERE, or WHERE:1 for a syntax error (the text is this one line).
      std::string what = e.what();
      if (what.rfind(where + ":1: ", 0) == 0) what = where + ": " + what.substr(where.size() + 4);
      throw InputError(what + " (the file was edited or damaged); rerun without --resume");
    }
    const JsonNode line(j, "", where);
    if (!j.is_object()) line.Fail("expected an object (one per line)");
    if (line_no == 1 && (!j.contains("format") || j.at("format") != format)) {
      line.FailKey("format", "not a file of this kind and version (expected \"" + format + "\")");
    }
    const JsonNode given = line.Get("checksum");
    const std::string want = CheckpointLineChecksum(sum, j);
    if (!given.value().is_string() || given.value().get<std::string>() != want) {
      given.Fail("does not match the contents (the file was edited or damaged); rerun without --resume");
    }
    sum = want;
    pos = end + 1;
    out.lines.push_back(std::move(j));
  }
  if (sum.empty()) throw InputError(path + ": empty; not a checkpoint");
  out.valid_bytes = pos;
  out.last_checksum = sum;
  return out;
}

nlohmann::json OutcomeToJson(const ScenarioOutcome& o) {
  return {{"cost", Number(o.cost)}, {"diverged", o.diverged}, {"progress", Number(o.progress)}, {"terms", Numbers(o.terms)}};
}

ScenarioOutcome OutcomeFromJson(const JsonNode& out) {
  ScenarioOutcome o;
  o.cost = out.Get("cost").NumberOrNaN();
  o.diverged = out.Get("diverged").Bool();
  o.progress = out.Get("progress").NumberOrNaN();
  o.terms = out.Get("terms").NumbersOrNaN();
  return o;
}

TuneCheckpoint ParseCheckpoint(const std::string& text, const std::string& path) {
  TuneCheckpoint c;
  RecordShape shape;
  long num_starts = -1;  // from the identity, when it says
  ChainedLines read = ReadChainedLines(text, path, kCheckpointFormat);
  for (size_t k = 0; k < read.lines.size(); ++k) {
    const long line_no = static_cast<long>(k) + 1;
    const std::string where = path + ":" + std::to_string(line_no);
    const nlohmann::json& j = read.lines[k];
    const JsonNode line(j, "", where);
    if (line_no == 1) {
      line.CheckKeys({"checksum", "format", "identity"});
      const JsonNode identity = line.Get("identity");  // a header without one is refused by name
      shape = ShapeFromIdentity(identity);
      c.identity = identity.value();
      if (line.Get("identity").Has("num_starts")) {
        num_starts = line.Get("identity").Get("num_starts").Integer(1, kMaxTuneStarts);
      }
      continue;
    }
    line.CheckKeys({"checksum", "elapsed_seconds", "record"});
    c.elapsed_seconds = line.Get("elapsed_seconds").Number();
    if (!line.Has("record")) continue;
    const JsonNode rec = line.Get("record");
    // starts[start] is allocated: a start index is bounded even when the identity gives no num_starts (a fuzz
    // finding: start 133333333 made a 1.7 kB file allocate 3.2 GB)
    const long start = rec.Get("start").Integer(-1, (num_starts > 0 ? num_starts : kMaxTuneStarts) - 1);
    if (start == -1) {
      if (c.has_initial || !c.starts.empty()) rec.Get("start").Fail("the initial record (-1) must come first, once");
      c.initial = RecordFromJson(rec, shape, -1, 0);
      c.has_initial = true;
      continue;
    }
    if (!c.has_initial) rec.Get("start").Fail("a start's record before the initial one");
    if (c.starts.size() <= static_cast<size_t>(start)) c.starts.resize(static_cast<size_t>(start) + 1);
    std::vector<EvaluationRecord>& records = c.starts[static_cast<size_t>(start)];
    records.push_back(RecordFromJson(rec, shape, static_cast<int>(start), static_cast<int>(records.size())));
  }
  c.valid_bytes = read.valid_bytes;
  c.dropped_torn_record = read.dropped_torn_record;
  c.last_checksum = read.last_checksum;
  return c;
}

TuneCheckpoint ReadCheckpoint(const std::string& path) { return ParseCheckpoint(ReadFileToString(path), path); }

void WriteCheckpoint(const std::string& path, const TuneCheckpoint& checkpoint) {
  WriteFileAtomic(path, SealCheckpointLines(CheckpointLines(checkpoint)));
}

CheckpointAppender::~CheckpointAppender() {
  if (file_ != nullptr) std::fclose(file_);
}

void CheckpointAppender::StartNew(const std::string& path, const nlohmann::json& identity) {
  StartNewWithHeader(path, HeaderLine(identity));
}

void CheckpointAppender::StartNewWithHeader(const std::string& path, const nlohmann::json& header) {
  path_ = path;
  checksum_.clear();
  pending_ = SealLine(header, &checksum_);
  new_file_ = true;
}

void CheckpointAppender::Continue(const std::string& path, const TuneCheckpoint& read) {
  Continue(path, read.valid_bytes, read.last_checksum);
}

void CheckpointAppender::Continue(const std::string& path, std::uintmax_t valid_bytes, const std::string& last_checksum) {
  path_ = path;
  checksum_ = last_checksum;
  keep_bytes_ = valid_bytes;
  cut_ = true;
}

void CheckpointAppender::Add(const EvaluationRecord& record, double elapsed_seconds) {
  AddLine(RecordLine(record, elapsed_seconds));
}

void CheckpointAppender::AddLine(const nlohmann::json& line) { pending_ += SealLine(line, &checksum_); }

void CheckpointAppender::Flush(double elapsed_seconds, bool always) {
  if (pending_.empty()) {
    if (!always) return;
    pending_ += SealLine({{"elapsed_seconds", elapsed_seconds}}, &checksum_);
  }
  if (new_file_) {
    // A new file appears whole, header and first records together: a kill before it leaves no checkpoint.
    WriteFileAtomic(path_, pending_);
    bytes_written_ += pending_.size();
    new_file_ = false;
    pending_.clear();
    return;
  }
  Append(pending_);
  pending_.clear();
}

void CheckpointAppender::Append(const std::string& bytes) {
  if (file_ == nullptr) {
    if (cut_) {  // drop the torn record a kill left, so the next line starts a line
      std::error_code ec;
      std::filesystem::resize_file(path_, keep_bytes_, ec);
      if (ec) throw InputError(path_ + ": cannot truncate the torn last record: " + ec.message());
      cut_ = false;
    }
    file_ = std::fopen(path_.c_str(), "ab");
    if (file_ == nullptr) throw InputError(path_ + ": cannot append: " + std::strerror(errno));
  }
  // One write of whole lines, flushed and synced as the atomic rewrite was: a kill can tear at most the last
  // line, which the reader drops.
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() || std::fflush(file_) != 0 ||
      ::fdatasync(fileno(file_)) != 0) {
    throw InputError(path_ + ": write failed: " + std::strerror(errno));
  }
  bytes_written_ += bytes.size();
}

std::string FirstIdentityDifference(const nlohmann::json& a, const nlohmann::json& b) {
  if (!a.is_object() || !b.is_object()) return a == b ? "" : "identity";
  for (auto it = a.begin(); it != a.end(); ++it) {
    if (!b.contains(it.key()) || b.at(it.key()) != it.value()) return it.key();
  }
  for (auto it = b.begin(); it != b.end(); ++it) {
    if (!a.contains(it.key())) return it.key();
  }
  return "";
}

}  // namespace t3tune
