// The FLS model file (docs/formats.md#model-file; JSON, "format": "t3fls/1" or "t3fls/2"), read with full validation.
//
//   FlsModel m = ReadModelFile("model.json");     // throws InputError("model.json: inputs[0].centres: ...")
//   WriteModelFile("copy.json", m);                // atomic; numbers round-trip exactly
//
// Unknown extra keys are allowed (the format may grow); missing or ill-typed ones are errors.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {

constexpr const char* kModelFormat = "t3fls/1";
// Format 2 adds "consequents" ("constant" | "first-order") and "output_reading"; written only for models that
// use them, so constant-consequent models keep format 1 and their bytes.
constexpr const char* kModelFormat2 = "t3fls/2";

// `source` names the file (or the enclosing key, e.g. "P.json: model") in error messages.
FlsModel ModelFromJson(const nlohmann::json& j, const std::string& source);
nlohmann::json ModelToJson(const FlsModel& model);

FlsModel ReadModelFile(const std::string& path);
void WriteModelFile(const std::string& path, const FlsModel& model);

}  // namespace t3tune
