// Tuning spec files: what a valid spec resolves to, and the one-line errors of malformed ones.
#include <gtest/gtest.h>

#include "t3tune/dynamics/builtin_plant.hpp"

#include <string>

#include "t3tune/core/input_error.hpp"
#include "t3tune/tune/tuning_spec.hpp"
#include "t3tune/tune/tune_outputs.hpp"
#include "t3tune/core/csv_table.hpp"

#include <stdexcept>
#include <vector>

namespace t3tune {
namespace {

const std::string kSpecDir = std::string(T3TUNE_TEST_DATA_DIR) + "/specs";

TuningSpec Parse(const std::string& text) { return ParseTuningSpec(text, "spec.yaml", ""); }

// Parses `text`, expects an InputError of one line that starts "spec.yaml" and contains `fragment`.
void ExpectError(const std::string& text, const std::string& fragment) {
  try {
    Parse(text);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("spec.yaml", 0), 0u) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << "message: " << msg << "\nwanted: " << fragment;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

const char* kMinimal = "variables: [eta]\nscenarios: {list: [{name: a}]}\n";

TEST(TuneSpec, ShorthandVariableTakesTheGainTableAndTheConfigValue) {
  const TuningSpec s = Parse(kMinimal);
  ASSERT_EQ(s.variables.size(), 1u);
  const GainInfo& eta = ControllerGainInfo(GainId::kEta);
  EXPECT_EQ(s.variables[0].id, GainId::kEta);
  EXPECT_EQ(s.variables[0].variable.name, "eta");
  EXPECT_EQ(s.variables[0].variable.lower, eta.lower);
  EXPECT_EQ(s.variables[0].variable.upper, eta.upper);
  EXPECT_EQ(s.variables[0].variable.log_scale, eta.log_scale);
  EXPECT_EQ(s.variables[0].variable.initial, ControllerGains()[GainId::kEta]);
  // Defaults of everything else.
  ASSERT_EQ(s.scenarios.size(), 1u);
  EXPECT_EQ(s.scenarios[0].name, "a");
  EXPECT_EQ(s.scenarios[0].config.scenario.t_final, Scenario().t_final);
  EXPECT_EQ(s.options.algorithm, TuneAlgorithm::kBobyqa);
  EXPECT_EQ(s.options.divergence_penalty, s.weights.max_finite_cost);
  EXPECT_TRUE(s.config_path.empty());
}

TEST(TuneSpec, FullSpecResolves) {
  const TuningSpec s = Parse(R"(
description: all keys
variables:
  - {name: q0, lower: 0.5, upper: 50, initial: 2, log_scale: false}
  - l21
objective:
  w_rmse: 2.0
  w_energy: 0.25
  penalties: {saturation: 1.5, total_variation: 0.125, estimation: 3, diverged: 5000}
scenarios:
  base: {t_final: 4.0, measurement_noise: {variance: 0.1, seed: 5}}
  vary:
    initial_error: [[1, 0, 1], [2, 0, 0]]
    disturbance: [case_study, zero]
  list:
    - {name: seeded, measurement_noise: {seed: 9}, plant: mild}
aggregate: quantile
quantile: 0.75
algorithm: nelder-mead
starts: 3
seed: 17
budget: {max_evaluations: 90, max_wall_seconds: 12.5}
initial_step: 0.2
checkpoint_interval_seconds: 3
)");
  EXPECT_EQ(s.description, "all keys");
  ASSERT_EQ(s.variables.size(), 2u);
  EXPECT_EQ(s.variables[0].variable.lower, 0.5);
  EXPECT_EQ(s.variables[0].variable.upper, 50.0);
  EXPECT_EQ(s.variables[0].variable.initial, 2.0);
  EXPECT_FALSE(s.variables[0].variable.log_scale);
  EXPECT_EQ(s.variables[1].id, GainId::kL21);
  EXPECT_EQ(s.weights.w_rmse, 2.0);
  EXPECT_EQ(s.weights.w_energy, 0.25);
  EXPECT_EQ(s.weights.w_saturation, 1.5);
  EXPECT_EQ(s.weights.w_total_variation, 0.125);
  EXPECT_EQ(s.weights.w_estimation, 3.0);
  EXPECT_EQ(s.weights.max_finite_cost, 5000.0);
  EXPECT_EQ(s.options.divergence_penalty, 5000.0);
  EXPECT_EQ(s.options.aggregate, TuneAggregate::kQuantile);
  EXPECT_EQ(s.options.quantile, 0.75);
  EXPECT_EQ(s.options.algorithm, TuneAlgorithm::kNelderMead);
  EXPECT_EQ(s.options.num_starts, 3);
  EXPECT_EQ(s.options.seed, 17u);
  EXPECT_EQ(s.options.max_evaluations, 90);
  EXPECT_EQ(s.options.max_wall_seconds, 12.5);
  EXPECT_EQ(s.options.initial_step, 0.2);
  EXPECT_EQ(s.options.checkpoint_interval_seconds, 3.0);

  // The product (first key slowest), then the list; every member starts from base.
  ASSERT_EQ(s.scenarios.size(), 5u);
  const char* names[] = {"s0", "s1", "s2", "s3", "seeded"};
  const double e0[] = {1, 1, 2, 2, 1};
  const Disturbance d[] = {Disturbance::kCaseStudy, Disturbance::kZero, Disturbance::kCaseStudy, Disturbance::kZero,
                           Disturbance::kCaseStudy};
  for (size_t i = 0; i < 5; ++i) {
    const Scenario& sc = s.scenarios[i].config.scenario;
    EXPECT_EQ(s.scenarios[i].name, names[i]);
    EXPECT_EQ(sc.initial_error[0], e0[i]) << i;
    const auto* plant = dynamic_cast<const BuiltinPlant*>(sc.plant.get());
    ASSERT_NE(plant, nullptr);
    EXPECT_EQ(plant->plant().disturbance, d[i]) << i;
    EXPECT_EQ(sc.t_final, 4.0);
    EXPECT_EQ(sc.measurement_noise_variance, 0.1);  // nested maps merge: the list entry kept base's variance
    EXPECT_EQ(sc.measurement_seed, i == 4 ? 9u : 5u);
    EXPECT_EQ(plant->plant().function, i == 4 ? PlantFunction::kMild : PlantFunction::kCaseStudy);
    EXPECT_EQ(s.scenarios[i].config.controller.ts, sc.ts);
  }
}

TEST(TuneSpec, ConfigFileGivesTheDefaultGainsAndTheBaseScenario) {
  const TuningSpec s = ReadTuningSpec(kSpecDir + "/with_config.yaml");
  EXPECT_EQ(s.config_path, kSpecDir + "/base_config.yaml");
  EXPECT_EQ(s.variables[0].variable.initial, 0.2);  // the config's eta, not the preset's
  EXPECT_EQ(s.variables[1].variable.initial, 4.0);  // the config's q0
  EXPECT_EQ(s.variables[1].variable.lower, 1.0);
  ASSERT_EQ(s.scenarios.size(), 2u);
  for (const SpecScenario& m : s.scenarios) {
    EXPECT_EQ(m.config.scenario.t_final, 3.0);
    EXPECT_EQ(m.config.scenario.measurement_noise_variance, 0.01);
    EXPECT_EQ(m.config.controller.gains[GainId::kEta], 0.2);
  }
  EXPECT_EQ(s.scenarios[0].config.scenario.measurement_seed, 5u);
  EXPECT_EQ(s.scenarios[1].config.scenario.measurement_seed, 9u);
  // --config replaces the spec's config: (and is taken as given, not relative to the spec).
  const std::string other = kSpecDir + "/../specs/base_config.yaml";
  EXPECT_EQ(ReadTuningSpec(kSpecDir + "/with_config.yaml", other).config_path, other);
}

TEST(TuneSpec, ResolvedJsonNamesEveryMember) {
  const TuningSpec s = ReadTuningSpec(kSpecDir + "/short.yaml");
  const nlohmann::json j = TuningSpecToJson(s);
  ASSERT_EQ(j.at("scenarios").size(), 4u);
  EXPECT_EQ(j.at("scenarios")[3].at("name"), "s3");
  EXPECT_EQ(j.at("scenarios")[3].at("scenario").at("process_noise").at("seed"), 4);
  EXPECT_EQ(j.at("variables")[1].at("name"), "q0");
  EXPECT_EQ(j.at("objective").at("w_energy"), 0.03);
}

TEST(TuneSpec, MalformedSpecsGetOneLineErrorsNamingTheKey) {
  // Unknown variable.
  ExpectError("variables: [etta]\nscenarios: {list: [{}]}\n", "spec.yaml:1: variables[0]: unknown gain 'etta'");
  ExpectError("variables:\n  - {name: q00}\nscenarios: {list: [{}]}\n", "spec.yaml:2: variables[0].name: unknown gain 'q00'");
  // Inverted bounds.
  ExpectError("variables:\n  - {name: eta, lower: 1, upper: 0.1}\nscenarios: {list: [{}]}\n",
              "spec.yaml:2: variables[0]: lower = 1 >= upper = 0.1 for gain 'eta'");
  // Empty ensemble, three ways.
  ExpectError("variables: [eta]\nscenarios: {list: []}\n", "scenarios: the ensemble is empty");
  ExpectError("variables: [eta]\nscenarios: {}\n", "scenarios: the ensemble is empty");
  ExpectError("variables: [eta]\n", "missing 'scenarios'");
  // Bad algorithm name.
  ExpectError(std::string(kMinimal) + "algorithm: LBFGS\n",
              "spec.yaml:3: algorithm: unknown algorithm 'LBFGS' (expected one of BOBYQA, SBPLX, COBYLA, NELDERMEAD, "
              "CRS2, ISRES, DIRECT, ESCH)");
  // Everything else a spec can get wrong.
  ExpectError(std::string(kMinimal) + "budgett: {max_evaluations: 3}\n", "spec.yaml:3: budgett: unknown key");
  ExpectError(std::string(kMinimal) + "budget: {max_evaluations: 2.5}\n", "budget.max_evaluations: expected an integer");
  ExpectError(std::string(kMinimal) + "budget: {max_evaluations: 0}\n", "budget.max_evaluations: expected an integer");
  ExpectError(std::string(kMinimal) + "starts: 5\nbudget: {max_evaluations: 4}\n",
              "TuneOptions::num_starts = 5; must be <= max_evaluations = 4");
  ExpectError(std::string(kMinimal) + "aggregate: median\n", "aggregate: 'median' is not one of mean, quantile");
  ExpectError(std::string(kMinimal) + "quantile: 0.5\n", "quantile: only meaningful with aggregate: quantile");
  ExpectError(std::string(kMinimal) + "aggregate: quantile\nquantile: 1.5\n", "quantile: 1.5 out of range [0, 1]");
  ExpectError("variables: [eta, eta]\nscenarios: {list: [{}]}\n", "variables[1]: gain 'eta' listed twice");
  ExpectError("variables:\n  - {name: l21, log_scale: true}\nscenarios: {list: [{}]}\n",
              "variable 'l21': log scale needs lower > 0");
  ExpectError("variables:\n  - {name: eta, lower: 1.0e-9}\nscenarios: {list: [{}]}\n",
              "variables[0].lower: 1e-09 outside the range of gain 'eta'");
  ExpectError("variables:\n  - {name: eta, lower: 1, upper: 2}\nscenarios: {list: [{}]}\n",
              "the config's value 0.1 of 'eta' is outside [1, 2]; give 'initial'");
  ExpectError("variables: []\nscenarios: {list: [{}]}\n", "variables: expected a non-empty list");
  ExpectError("scenarios: {list: [{}]}\n", "missing 'variables'");
  ExpectError("variables: [eta]\nscenarios:\n  list:\n    - {t_finall: 2}\n",
              "spec.yaml:4: scenarios.list[0]: scenario.t_finall: unknown key");
  ExpectError("variables: [eta]\nscenarios:\n  list:\n    - {t_final: -2}\n", "scenario.t_final: -2 out of range");
  ExpectError("variables: [eta]\nscenarios:\n  vary: {initial_error: []}\n",
              "scenarios.vary.initial_error: expected a non-empty list");
  ExpectError("variables: [eta]\nscenarios:\n  list: [{name: a}, {name: a}]\n", "two members are named 'a'");
  ExpectError(std::string(kMinimal) + "objective: {w_rmse: 0}\n", "objective: every weight is 0");
  ExpectError(std::string(kMinimal) + "objective: {penalties: {diverged: 0}}\n",
              "objective.penalties.diverged: must be > 0");
  ExpectError("variables: [eta\nscenarios: {}\n", "YAML syntax error");
  ExpectError("- just\n- a list\n", "expected a mapping");
}

// A scenario name is a column of history.csv (cost_NAME), which has no quoting: names that would not read back
// as written are refused at load, with the key. Any other name round-trips through the history's writer and
// reader, bytes and order kept.
TEST(TuneSpec, ScenarioNamesMustBeHistoryColumnNames) {
  auto spec_named = [](const std::string& yaml_name) {
    return "variables: [eta]\nscenarios:\n  list:\n    - {name: " + yaml_name + "}\n";
  };
  ExpectError(spec_named("'left,right'"), "spec.yaml:4: scenarios.list[0].name: scenario name 'left,right' contains ','");
  ExpectError(spec_named("\"two\\nlines\""), "contains a control character or line break");
  ExpectError(spec_named("\"cr\\r\""), "contains a control character or line break");
  ExpectError(spec_named("'say \"hi\"'"), "contains '\"'");
  ExpectError(spec_named("'trailing '"), "starts or ends with a space");

  const std::vector<std::string> legal = {"turn r=0.5 m; v=1 m/s (left)", " leading space", "#3", "1e3",
                                          "caf\xc3\xa9", "a'b"};
  TuneSummary summary;
  for (const std::string& name : legal) {
    std::string quoted = "'";
    for (char c : name) quoted += c == '\'' ? std::string("''") : std::string(1, c);
    const TuningSpec spec = Parse(spec_named(quoted + "'"));
    ASSERT_EQ(spec.scenarios.size(), 1u);
    EXPECT_EQ(spec.scenarios[0].name, name);
    summary.scenario_names.push_back(name);
  }
  summary.variable_names = {"eta"};
  EvaluationRecord r;
  r.x = {0.25};
  for (size_t k = 0; k < legal.size(); ++k) r.scenario_costs.push_back(1.0 / static_cast<double>(k + 3));
  r.cost = 0.5;
  summary.history = {r, r};
  const CsvTable written = TuneHistoryTable(summary);
  const CsvTable read = ParseCsv(FormatCsv(written), "history.csv");
  EXPECT_EQ(read.names, written.names);
  EXPECT_EQ(read.columns, written.columns);
  for (size_t k = 0; k < legal.size(); ++k) EXPECT_EQ(read.names[read.names.size() - legal.size() + k], "cost_" + legal[k]);

  // The writer's own guard, for names that did not come through a spec.
  summary.scenario_names[0] = "a,b";
  EXPECT_THROW(FormatCsv(TuneHistoryTable(summary)), std::invalid_argument);
  EXPECT_EQ(CsvColumnNameProblem("cost_a,b"), "contains ',' (the CSV cell separator)");
  EXPECT_EQ(CsvColumnNameProblem("0.5"), "is a number");
  EXPECT_EQ(CsvColumnNameProblem("#t"), "starts with '#' (a CSV comment)");
  EXPECT_EQ(CsvColumnNameProblem(""), "is empty");
  EXPECT_EQ(CsvColumnNameProblem("cost_s0"), "");
}

TEST(TuneSpec, MissingFilesNameThemselves) {
  try {
    ReadTuningSpec(kSpecDir + "/does_not_exist.yaml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.yaml"), std::string::npos);
  }
  try {
    ParseTuningSpec("config: nowhere.yaml\nvariables: [eta]\nscenarios: {list: [{}]}\n", "spec.yaml", "/tmp");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/nowhere.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace t3tune
