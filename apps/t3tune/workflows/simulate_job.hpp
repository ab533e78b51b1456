// What `t3tune simulate` and the Python module's simulate() share: a parameter file applied to a config, and
// the summary written to summary.json, so both front ends give the same numbers and the same bytes.
//
//   SimConfig config = ReadSimConfig("c.yaml");
//   ApplySimulateParams("tuned.json", &config);            // optional
//   Trajectory traj;
//   SimulateJob job = RunSimulateJob(config, &traj);       // job.summary is summary.json
#pragma once

#include <atomic>
#include <string>

#include <nlohmann/json.hpp>

#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/rollout.hpp"

namespace t3tune {

// A full parameter file (t3tune-params/1, or tune's tuned.json with its whole controller) replaces the
// controller; a plain {"gains": {...}} object only sets those gains. InputError names the file and the key.
// With take_scenario (no config given), a tuned.json's `scenario` (what it was tuned on) replaces the scenario.
void ApplySimulateParams(const std::string& params_path, SimConfig* config, bool take_scenario = false);
// The same for a JSON value already read; `source` names it in messages.
void ApplySimulateParamsJson(const nlohmann::json& j, const std::string& source, SimConfig* config,
                             bool take_scenario = false);

struct SimulateJob {
  RolloutResult result;
  nlohmann::json summary;  // metrics, status, preset, integrator, the scenario and the controller
};

// One closed-loop rollout of the config; records every grid point into *trajectory when given. Setting
// *cancel stops it within one control period with Cancelled (core/cancel.hpp).
SimulateJob RunSimulateJob(const SimConfig& config, Trajectory* trajectory,
                           const std::atomic<bool>* cancel = nullptr);

}  // namespace t3tune
