// The versioned parameter file (docs/formats.md#parameter-file): everything the deployed controller needs, in one JSON file
// that the library reads back bit for bit (load(save(c)) == c), so what runs on the robot is what was tuned.
//
//   ParameterFile pf;
//   pf.controller = MakeControllerConfig(ControllerPreset::kDefault);
//   pf.controller.gains.Set("eta", 0.2);
//   pf.provenance.spec = "tuning/case_study.yaml";  pf.provenance.seed = 7;  pf.provenance.cost = 0.93;
//   pf.provenance.date = UtcTimestamp();
//   WriteParameterFile("out/params.json", pf);                  // atomic; validated before writing
//   ControllerConfig c = LoadParameterFile("out/params.json");  // InputError("out/params.json: controller.gains.eta: ...")
//
// Format ("format": "t3tune-params/1"; docs/deploy.md has an example):
//   {"format": "t3tune-params/1",
//    "provenance": {"tool_version": "0.1.0", "date": "2025-01-01T00:00:00Z", "spec": "...", "seed": 7 | null,
//                   "cost": 0.93 | null, "source": "..."},
//    "controller": {"preset": "default", "ts": 0.001, "u_max": 10,
//                   "parts": {"feedforward": true, "optimal": true, "compensator": true, "estimator": true,
//                             "adaptation": true, "saturation": true},
//                   "optimal_inputs": "both", "compensator_channel": "u1", "couple_u1": false,
//                   "compensator_zeta": false, "anti_windup": true, "sigma_dot_source": "model",
//                   "adaptation_signal": "prediction_error", "estimator_target": "error_dynamics",
//                   "gains": {"l11": 1, ..., "w_max": 50}},        every gain of ControllerGainInfo(), by name
//    "model": {the model file (docs/formats.md#model-file): "format": "t3fls/1", ...}}  the estimator with its initial consequents
//
// Validation on load (each failure is one InputError line naming the file and the key): the format string
// (another version is refused, not guessed at); every controller key present, of the right type, and no
// unknown key inside "controller" (a misspelt switch must not fall back silently to a default); every gain
// present, no unknown gain, each inside its [lower, upper] (or equal to the named preset's own literal value);
// the model valid (sizes of widths vs centres and of the rule vectors vs the grid, 0 < wl <= wu, levels) with
// inputs that are controller signals; ts and u_max finite and > 0. "provenance" may carry extra keys.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "t3tune/control/controller_config.hpp"

namespace t3tune {

constexpr const char* kParameterFileFormat = "t3tune-params/1";

// Where the numbers came from. Informational: loading never depends on it (beyond its types).
struct ParameterProvenance {
  std::string tool_version = T3TUNE_VERSION;  // the t3tune that wrote the file
  std::string date;                           // ISO 8601 UTC, e.g. "2025-01-01T00:00:00Z"; "" when unknown
  std::string spec;                           // tuning spec the gains came from; "" when not tuned
  std::optional<std::uint64_t> seed;          // the tuner's seed
  std::optional<double> cost;                 // the tuned cost (finite)
  std::string source;                         // free text: the command or config that produced the file
};

struct ParameterFile {
  ControllerConfig controller;  // composition, gains, ts, u_max, estimator model (initial consequents)
  ParameterProvenance provenance;
  // Optional: the scenario the parameters were tuned on, in the sim config's `scenario:` format (null when
  // absent); `simulate --params` runs it when no config is given. Checked when read.
  nlohmann::json scenario;
};

// `source` names the text in messages (normally the file path).
ParameterFile ParameterFileFromJson(const nlohmann::json& j, const std::string& source);
// Throws InputError when the controller could not be read back (an invalid model, a gain out of range).
nlohmann::json ParameterFileToJson(const ParameterFile& pf);

ParameterFile ReadParameterFile(const std::string& path);
// Validates first (InputError "PATH: refusing to write ..."), then writes atomically.
void WriteParameterFile(const std::string& path, const ParameterFile& pf);
// The controller of a parameter file (what `t3tune simulate --params P.json` runs).
ControllerConfig LoadParameterFile(const std::string& path);
// True when j claims to be a parameter file ("format": "t3tune-params/...", any version, so that a wrong
// version is reported by ParameterFileFromJson instead of being read as something else).
bool IsParameterFile(const nlohmann::json& j);

// The output of `t3tune tune` (DIR/tuned.json, "format": "t3tune-tuned/1", see tune/tune_outputs.hpp) as a
// parameter file: its full "controller" section (every gain, the composition, the estimator model) read with the
// same validation, its provenance mapped (version, spec, seed, best_cost; date = now). Anything else is
// refused as ParameterFileFromJson refuses it.
constexpr const char* kTunedFileFormat = "t3tune-tuned/1";
ParameterFile ParameterFileFromTunedJson(const nlohmann::json& j, const std::string& source);
// Either format, by its "format" key ("t3tune-tuned/..." of any version: the tuned reader, which refuses a
// version other than kTunedFileFormat; anything else: ParameterFileFromJson, which refuses a format other than
// kParameterFileFormat).
ParameterFile ParameterFileFromEitherJson(const nlohmann::json& j, const std::string& source);
ParameterFile ReadParameterOrTunedFile(const std::string& path);

// Exact equality of everything a parameter file stores (doubles compared bit for bit). On a difference writes
// its key to *difference (e.g. "controller.gains.eta: 0.1 vs 0.2").
bool SameControllerConfig(const ControllerConfig& a, const ControllerConfig& b, std::string* difference = nullptr);
bool SameParameterFile(const ParameterFile& a, const ParameterFile& b, std::string* difference = nullptr);

// The estimator model the controller actually runs: the structure of `estimator.model` with the numbers of
// `estimator.flat` (which Step and ControllerState read; a tuner may have changed them in place).
FlsModel EstimatorModelInUse(const EstimatorModel& estimator);

// The current time as ISO 8601 UTC ("2025-01-01T00:00:00Z").
std::string UtcTimestamp();

}  // namespace t3tune
