// A tuning spec (YAML, under tuning/): which controller gains to tune, the objective, the scenario ensemble and
// the optimiser. Every key is checked; a bad spec is one InputError line naming the file, the line and the key,
// e.g. "tuning/x.yaml:7: variables[1].name: unknown gain 'etta' (gains: l11, ...)".
//
//   description: "the case study, 8 scenarios"   # optional, copied to the outputs
//   config: ../configs/base.yaml   # optional base simulation config (simulate's format), relative to this file;
//                                  # `t3tune tune --config` overrides it; absent: the default-preset case study
//   variables:                     # at least one, by gain name (control/controller_gains.hpp)
//     - name: q0
//       lower: 0.1                 # optional: the gain's own range; must lie inside it
//       upper: 1000.0
//       initial: 10.0              # optional: the config's value (the "default gains")
//       log_scale: true            # optional: the gain's own flag; needs lower > 0
//     - eta                        # shorthand: everything from the gain table and the config
//   objective:                     # per rollout: w_rmse*RMSE + w_energy*energy + penalties (sim/metrics.hpp)
//     w_rmse: 1.0
//     w_energy: 0.01
//     penalties: {saturation: 0.0, total_variation: 0.0, estimation: 0.0, diverged: 1.0e6}
//                                  # diverged: finite costs are capped there; a diverged rollout costs 1.5-2x it
//   scenarios:                     # the ensemble, each member one rollout; at least one member
//     base: {t_final: 10.0}        # scenario keys (simulate's `scenario:` section) applied to every member
//     vary:                        # the product of these lists (first key slowest), members s0, s1, ...
//       initial_error: [[1, 0, 1], [-1, 0.5, 0.5]]
//       measurement_noise: [{variance: 0.0}, {variance: 0.05, seed: 3}]
//     generate:                    # sampled members, after the product (docs/tuning.md, "Generated ensembles")
//       count: 4096                # >= 1
//       seed: 7                    # optional, default 1; member m's draws depend on (seed, m) alone
//       initial_error: {uniform: [[-1, 1], [-0.5, 0.5], [-1, 1]]}   # a list of ranges: a list value
//       measurement_noise.variance: {uniform: [0, 0.1]}            # dotted path into a nested key
//       measurement_noise.seed: {integer: [1, 1000000]}            # inclusive
//       process_noise.variance: {normal: [0.02, 0.01], clip: [0, 0.1]}
//       disturbance: {choice: [case_study, zero]}                  # any scenario values, equally likely
//     list:                        # explicit members, appended last
//       - {name: no_disturbance, disturbance: zero}
//   aggregate: mean                # mean | quantile (robust tuning)
//   quantile: 0.9                  # with aggregate: quantile, in [0, 1]
//   algorithm: BOBYQA              # BOBYQA SBPLX COBYLA NELDERMEAD CRS2 ISRES DIRECT ESCH
//   starts: 1                      # multi-start: start 0 at the initial point, the rest a seeded design
//   seed: 1
//   budget: {max_evaluations: 300, max_wall_seconds: 0}   # 0 s: no wall-time limit
//   initial_step: 0.1              # NLopt's initial step as a fraction of each variable's (log) range
//   checkpoint_interval_seconds: 10
//
// A member's scenario is the config's scenario, then `base`, then its `vary` values, its sampled values or its
// `list` entry, merged key by key (nested maps such as measurement_noise merge too). Unnamed members are s0, s1,
// ... by position.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/control/controller_gains.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/cost_term.hpp"
#include "t3tune/sim/metrics.hpp"
#include "t3tune/tune/tuner.hpp"

namespace t3tune {

struct TunedGain {
  GainId id;
  TuningVariable variable;  // variable.name == GainIdToString(id)
};

struct SpecScenario {
  std::string name;
  SimConfig config;  // the member's scenario and the base controller (controller.ts == scenario.ts)
};

struct TuningSpec {
  std::string path;         // the spec file, as given
  std::string config_path;  // the base config actually used ("" = default-preset case study)
  std::string description;
  std::vector<TunedGain> variables;
  std::vector<SpecScenario> scenarios;
  CostWeights weights;      // weights.max_finite_cost == options.divergence_penalty
  // Terms a library user adds to the objective in C++ (sim/cost_term.hpp); not part of the YAML format.
  std::vector<CostTermPtr> extra_cost_terms;
  TuneOptions options;      // algorithm, starts, seed, budget, aggregate, initial step, checkpoint interval
};

// `config_override` (non-empty) replaces the spec's `config:` key; it is relative to the working directory.
TuningSpec ReadTuningSpec(const std::string& path, const std::string& config_override = "");
// `source` names the text in messages; the spec's `config:` resolves against `base_dir`. `name_lines` = false
// for a text the program generated (e.g. from a Python dict): messages then name the key only.
TuningSpec ParseTuningSpec(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                           const std::string& config_override = "", bool name_lines = true);

// A validation spec (`t3tune validate`): the same format with `variables` optional (a tuning spec works as
// one; its variables are checked, then dropped: validation evaluates one parameter set, no search).
TuningSpec ReadValidationSpec(const std::string& path, const std::string& config_override = "");
TuningSpec ParseValidationSpec(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                               const std::string& config_override = "", bool name_lines = true);

// The spec resolved to plain data (variables, every member's scenario and controller, weights): what a
// checkpoint's problem fingerprint and summary.json record.
nlohmann::json TuningSpecToJson(const TuningSpec& spec);

}  // namespace t3tune
