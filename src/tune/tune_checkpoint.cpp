#include "t3tune/tune/tune_checkpoint.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/core/json_node.hpp"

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
  for (size_t i = 0; i < outs.Size(); ++i) {
    const JsonNode out = outs.Element(i);
    ScenarioOutcome o;
    o.cost = out.Get("cost").NumberOrNaN();
    o.diverged = out.Get("diverged").Bool();
    o.progress = out.Get("progress").NumberOrNaN();
    o.terms = out.Get("terms").NumbersOrNaN();
    r.outcomes.push_back(std::move(o));
  }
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
  const JsonNode top(j, "", path);
  if (!j.is_object() || !j.contains("format") || j.at("format") != kCheckpointFormat) {
    top.FailKey("format", std::string("not a tuning checkpoint of this version (expected \"") + kCheckpointFormat + "\")");
  }
  const JsonNode sum = top.Get("checksum");
  if (!sum.value().is_string() || sum.value().get<std::string>() != CheckpointChecksum(j)) {
    sum.Fail("does not match the contents (the file was edited or damaged); rerun without --resume");
  }
  TuneCheckpoint c;
  c.identity = top.Get("identity").value();
  const RecordShape shape = ShapeFromIdentity(top.Get("identity"));
  c.elapsed_seconds = top.Get("elapsed_seconds").NumberOrNaN();
  if (top.Has("initial")) {
    c.has_initial = true;
    c.initial = RecordFromJson(top.Get("initial"), shape, -1, 0);
  }
  const JsonNode starts = top.Get("starts");
  for (size_t s = 0; s < starts.Size(); ++s) {
    const JsonNode start = starts.Element(s);
    std::vector<EvaluationRecord> records;
    for (size_t k = 0; k < start.Size(); ++k) {
      records.push_back(RecordFromJson(start.Element(k), shape, static_cast<int>(s), static_cast<int>(k)));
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
