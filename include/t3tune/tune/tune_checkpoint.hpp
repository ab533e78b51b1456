// The tuner's checkpoint: the run's identity (what must not change for a resume to be exact) and every
// evaluation so far, per start. JSON ("format": "t3tune-checkpoint/1"); doubles are written in shortest
// round-trip form, so replayed costs are bit-identical. Non-finite scenario terms are stored as null.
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

void WriteCheckpoint(const std::string& path, const TuneCheckpoint& checkpoint);  // atomic
TuneCheckpoint ReadCheckpoint(const std::string& path);

// The first key where two identities differ ("algorithm", "variables", "problem", ...), or "" when equal.
std::string FirstIdentityDifference(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace t3tune
