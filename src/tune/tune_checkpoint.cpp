#include "t3tune/tune/tune_checkpoint.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"

namespace t3tune {
namespace {

constexpr const char* kCheckpointFormat = "t3tune-checkpoint/2";

// JSON has no NaN or infinity; nlohmann writes them as null, and null reads back as NaN.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json Numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double d : v) a.push_back(Number(d));
  return a;
}

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  const nlohmann::json& At(const nlohmann::json& j, const char* key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) throw InputError::AtKey(path_, where + key, "missing");
    return j.at(key);
  }
  double Double(const nlohmann::json& j, const std::string& where) const {
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) throw InputError::AtKey(path_, where, "expected a number");
    return j.get<double>();
  }
  std::vector<double> Doubles(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_array()) throw InputError::AtKey(path_, where, "expected an array of numbers");
    std::vector<double> v;
    for (size_t i = 0; i < j.size(); ++i) v.push_back(Double(j[i], where + "[" + std::to_string(i) + "]"));
    return v;
  }
  int Int(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_number_integer()) throw InputError::AtKey(path_, where, "expected an integer");
    return j.get<int>();
  }
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    throw InputError::AtKey(path_, where, what);
  }
  bool Bool(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_boolean()) throw InputError::AtKey(path_, where, "expected true or false");
    return j.get<bool>();
  }

 private:
  std::string path_;
};

nlohmann::json RecordToJson(const EvaluationRecord& r) {
  nlohmann::json outcomes = nlohmann::json::array();
  for (const ScenarioOutcome& o : r.outcomes) {
    outcomes.push_back({{"cost", Number(o.cost)},
                        {"diverged", o.diverged},
                        {"progress", Number(o.progress)},
                        {"terms", Numbers(o.terms)}});
  }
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

RecordShape ShapeFromIdentity(const nlohmann::json& identity, const Reader& rd) {
  RecordShape shape;
  const nlohmann::json& vars = rd.At(identity, "variables", "identity.");
  if (!vars.is_array() || vars.empty()) rd.Fail("identity.variables", "expected a non-empty array");
  for (size_t i = 0; i < vars.size(); ++i) {
    const std::string w = "identity.variables[" + std::to_string(i) + "].";
    shape.lower.push_back(rd.Double(rd.At(vars[i], "lower", w), w + "lower"));
    shape.upper.push_back(rd.Double(rd.At(vars[i], "upper", w), w + "upper"));
    if (!(shape.lower.back() <= shape.upper.back())) rd.Fail(w + "lower", "expected finite bounds, lower <= upper");
  }
  const int m = rd.Int(rd.At(identity, "num_scenarios", "identity."), "identity.num_scenarios");
  if (m < 1) rd.Fail("identity.num_scenarios", "expected an integer >= 1");
  shape.num_scenarios = static_cast<size_t>(m);
  return shape;
}

EvaluationRecord RecordFromJson(const nlohmann::json& j, const Reader& rd, const std::string& where,
                                const RecordShape& shape, int start, int index) {
  EvaluationRecord r;
  r.start = rd.Int(rd.At(j, "start", where), where + "start");
  r.index_in_start = rd.Int(rd.At(j, "index", where), where + "index");
  r.u = rd.Doubles(rd.At(j, "u", where), where + "u");
  r.x = rd.Doubles(rd.At(j, "x", where), where + "x");
  r.cost = rd.Double(rd.At(j, "cost", where), where + "cost");
  r.scenario_costs = rd.Doubles(rd.At(j, "scenario_costs", where), where + "scenario_costs");
  r.num_diverged = rd.Int(rd.At(j, "num_diverged", where), where + "num_diverged");
  const nlohmann::json& outs = rd.At(j, "outcomes", where);
  if (!outs.is_array()) rd.Fail(where + "outcomes", "expected an array");
  for (size_t i = 0; i < outs.size(); ++i) {
    const std::string w = where + "outcomes[" + std::to_string(i) + "].";
    ScenarioOutcome o;
    o.cost = rd.Double(rd.At(outs[i], "cost", w), w + "cost");
    o.diverged = rd.Bool(rd.At(outs[i], "diverged", w), w + "diverged");
    o.progress = rd.Double(rd.At(outs[i], "progress", w), w + "progress");
    o.terms = rd.Doubles(rd.At(outs[i], "terms", w), w + "terms");
    r.outcomes.push_back(std::move(o));
  }
  // Everything later code indexes by variable or by scenario is checked here, so a short array is a message,
  // not a read past the end.
  const auto expect_size = [&](const char* key, size_t got, size_t want, const char* of) {
    if (got != want) {
      rd.Fail(where + key, "expected " + std::to_string(want) + " entries (one per " + of + "), got " +
                               std::to_string(got));
    }
  };
  expect_size("u", r.u.size(), shape.lower.size(), "variable");
  expect_size("x", r.x.size(), shape.lower.size(), "variable");
  expect_size("scenario_costs", r.scenario_costs.size(), shape.num_scenarios, "scenario");
  expect_size("outcomes", r.outcomes.size(), shape.num_scenarios, "scenario");
  if (r.start != start) rd.Fail(where + "start", "expected " + std::to_string(start));
  if (r.index_in_start != index) rd.Fail(where + "index", "expected " + std::to_string(index));
  if (!std::isfinite(r.cost)) rd.Fail(where + "cost", "expected a finite number");
  for (size_t i = 0; i < r.x.size(); ++i) {
    if (!(r.x[i] >= shape.lower[i] && r.x[i] <= shape.upper[i])) {
      rd.Fail(where + "x[" + std::to_string(i) + "]",
              FormatDouble(r.x[i]) + " outside the variable's bounds [" + FormatDouble(shape.lower[i]) + ", " +
                  FormatDouble(shape.upper[i]) + "]");
    }
  }
  for (size_t i = 0; i < r.scenario_costs.size(); ++i) {
    if (!std::isfinite(r.scenario_costs[i])) {
      rd.Fail(where + "scenario_costs[" + std::to_string(i) + "]", "expected a finite number");
    }
  }
  int diverged = 0;
  for (const ScenarioOutcome& o : r.outcomes) diverged += o.diverged ? 1 : 0;
  if (r.num_diverged != diverged) {
    rd.Fail(where + "num_diverged", "expected " + std::to_string(diverged) + " (the diverged outcomes)");
  }
  return r;
}

}  // namespace

nlohmann::json CheckpointToJson(const TuneCheckpoint& c) {
  nlohmann::json starts = nlohmann::json::array();
  for (const auto& records : c.starts) {
    nlohmann::json a = nlohmann::json::array();
    for (const EvaluationRecord& r : records) a.push_back(RecordToJson(r));
    starts.push_back(a);
  }
  nlohmann::json j = {{"format", kCheckpointFormat},
                      {"identity", c.identity},
                      {"elapsed_seconds", c.elapsed_seconds},
                      {"starts", starts}};
  if (c.has_initial) j["initial"] = RecordToJson(c.initial);
  j["checksum"] = CheckpointChecksum(j);
  return j;
}

std::string CheckpointChecksum(const nlohmann::json& j) {
  nlohmann::json body = j;
  if (body.is_object()) body.erase("checksum");
  // FNV-1a (64 bit) of the compact dump: objects dump with sorted keys and doubles in shortest round-trip
  // form, so the text (and the sum) is the same after a read.
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : body.dump()) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, h);
  return std::string("fnv1a64:") + hex;
}

TuneCheckpoint CheckpointFromJson(const nlohmann::json& j, const std::string& path) {
  const Reader rd(path);
  if (!j.is_object() || !j.contains("format") || j.at("format") != kCheckpointFormat) {
    throw InputError::AtKey(path, "format", std::string("not a tuning checkpoint of this version (expected \"") +
                                                kCheckpointFormat + "\")");
  }
  const nlohmann::json& sum = rd.At(j, "checksum", "");
  if (!sum.is_string() || sum.get<std::string>() != CheckpointChecksum(j)) {
    rd.Fail("checksum", "does not match the contents (the file was edited or damaged); rerun without --resume");
  }
  TuneCheckpoint c;
  c.identity = rd.At(j, "identity", "");
  const RecordShape shape = ShapeFromIdentity(c.identity, rd);
  c.elapsed_seconds = rd.Double(rd.At(j, "elapsed_seconds", ""), "elapsed_seconds");
  if (j.contains("initial")) {
    c.has_initial = true;
    c.initial = RecordFromJson(j.at("initial"), rd, "initial.", shape, -1, 0);
  }
  const nlohmann::json& starts = rd.At(j, "starts", "");
  if (!starts.is_array()) throw InputError::AtKey(path, "starts", "expected an array");
  for (size_t s = 0; s < starts.size(); ++s) {
    if (!starts[s].is_array()) throw InputError::AtKey(path, "starts[" + std::to_string(s) + "]", "expected an array");
    std::vector<EvaluationRecord> records;
    for (size_t k = 0; k < starts[s].size(); ++k) {
      records.push_back(RecordFromJson(starts[s][k], rd, "starts[" + std::to_string(s) + "][" + std::to_string(k) + "].",
                                       shape, static_cast<int>(s), static_cast<int>(k)));
    }
    c.starts.push_back(std::move(records));
  }
  return c;
}

void WriteCheckpoint(const std::string& path, const TuneCheckpoint& checkpoint) {
  WriteJsonFileAtomic(path, CheckpointToJson(checkpoint));
}

TuneCheckpoint ReadCheckpoint(const std::string& path) { return CheckpointFromJson(ReadJsonFile(path), path); }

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
