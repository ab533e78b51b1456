// The tuner's checkpoint: the run's identity (what must not change for a resume to be exact) and every
// evaluation so far, per start. JSON ("format": "t3tune-checkpoint/2"); doubles are written in shortest
// round-trip form, so replayed costs are bit-identical. Non-finite scenario terms are stored as null.
// "checksum" (CheckpointChecksum) covers the rest of the document; reading checks it, then every record
// against the identity: u and x have one entry per identity.variables (x within their bounds), scenario_costs
// and outcomes one per identity.num_scenarios, start and index match the record's place, costs are finite,
// num_diverged counts the diverged outcomes.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/tune/evaluation_record.hpp"

namespace t3tune {

struct TuneCheckpoint {
  nlohmann::json identity;         // algorithm, seed, starts, aggregate, variables, problem fingerprint, ...
  double elapsed_seconds = 0.0;    // wall time of all sessions so far
  bool has_initial = false;
  EvaluationRecord initial;
  std::vector<std::vector<EvaluationRecord>> starts;  // starts[s][k]
};

nlohmann::json CheckpointToJson(const TuneCheckpoint& checkpoint);
// Throws InputError("PATH: key: ...") for a malformed file.
TuneCheckpoint CheckpointFromJson(const nlohmann::json& j, const std::string& path);

// "fnv1a64:<16 hex digits>" of the document without its "checksum" key.
std::string CheckpointChecksum(const nlohmann::json& j);

void WriteCheckpoint(const std::string& path, const TuneCheckpoint& checkpoint);  // atomic
TuneCheckpoint ReadCheckpoint(const std::string& path);

// The first key where two identities differ ("algorithm", "variables", "problem", ...), or "" when equal.
std::string FirstIdentityDifference(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace t3tune
