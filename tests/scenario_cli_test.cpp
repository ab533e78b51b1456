// The scenario kinds from the command line and the tuner: malformed plant, reference and start blocks are
// one line and exit status 2 with nothing written; a lane change on a formula plant tunes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

std::string Dir() {
  const std::string d = testing::TempDir() + "/scenario_cli_" + std::to_string(getpid());
  fs::create_directories(d);
  return d;
}

int RunT3tune(const std::string& args, std::string* err) {
  const std::string err_path = Dir() + "/err.txt";
  const int status = std::system((std::string(T3TUNE_BINARY) + " " + args + " > /dev/null 2> " + err_path).c_str());
  std::ifstream f(err_path);
  std::stringstream ss;
  ss << f.rdbuf();
  *err = ss.str();
  return WEXITSTATUS(status);
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

struct BadCase {
  const char* scenario;  // the `scenario:` block
  const char* message;   // expected in the one-line message, after "FILE: "
};

TEST(ScenarioCli, MalformedBlocksAreOneLineAndExitTwoWithNothingWritten) {
  const std::string dir = Dir();
  Write(dir + "/path.csv", "t,x,y\n0,0,0\n1,1,0\n0.5,2,0\n3,3,0\n");  // t goes back on line 4
  Write(dir + "/short.csv", "t,x,y\n0,0,0\n1,1,0\n");
  Write(dir + "/noy.csv", "t,x\n0,0\n1,1\n2,2\n3,3\n");
  Write(dir + "/model_bad_input.json", "");
  const BadCase cases[] = {
      {"plant: {kind: expression, F: 'z1 + * z2'}", "scenario.plant.F: F = 'z1 + * z2': "},
      {"plant: {kind: expression, F: 'z1 + q'}", "scenario.plant.F: F = 'z1 + q': Unexpected token \"q\""},
      {"plant: {kind: expression, F: 'sin(z1'}", "scenario.plant.F: F = 'sin(z1': "},
      {"plant: {kind: expression, F: 'z1', d: 'cos(t) +'}", "scenario.plant.d: d = 'cos(t) +': "},
      {"plant: {kind: expression}", "scenario.plant: missing `F`"},
      {"plant: {kind: expression, F: z1, mass: 2}", "scenario.plant.mass: unknown key (allowed: F, d, kind)"},
      {"plant: {kind: warp}", "scenario.plant: 'warp' is not one of case_study, expression, mild, model, zero"},
      {"plant: {F: z1}", "scenario.plant: missing `kind`"},
      {"plant: {kind: model}", "scenario.plant: missing `file`"},
      {"plant: {kind: expression, F: z1}\n  disturbance: zero", "scenario.plant: scenario.disturbance is for the"},
      {"reference: {kind: table, file: path.csv}", "path.csv:4: t must increase strictly"},
      {"reference: {kind: table, file: short.csv}", "short.csv: a table reference needs at least 4 rows, got 2"},
      {"reference: {kind: table, file: noy.csv}", "noy.csv: missing column 'y'"},
      {"reference: {kind: table, file: missing.csv}", "missing.csv"},
      {"reference: {kind: circle, radius: -1}", "scenario.reference.radius: -1 out of range (must be > 0)"},
      {"reference: {kind: line, angle: 1.5707963267948966}", "scenario.reference: the path is singular in the x-chart at t = 0 s"},
      {"reference: {kind: circle, chart: x}", "scenario.reference: the path is singular in the x-chart at t = 3.14"},
      {"reference: {kind: lane_change, start: [1]}", "scenario.reference.start: expected a list of 2 numbers"},
      {"reference: {kind: circle, direction: left}", "scenario.reference.direction: 'left' is not one of ccw, cw"},
      {"initial_pose: {x: 0, y: 0, theta: 2}", "scenario.initial_pose: theta outside the x-chart's domain"},
      {"initial_error: [1, 0, 1]\n  initial_state: [0, 0, 0]", "scenario: give one of initial_error, initial_state"},
      {"actuator_time_constant: [0.1, -1]", "scenario.actuator_time_constant[1]: must be >= 0"},
      {"reference: {kind: sinusoid, wavelength: 0}", "scenario.reference.wavelength: 0 out of range (must be > 0)"},
  };
  int n = 0;
  for (const BadCase& c : cases) {
    const std::string config = dir + "/bad" + std::to_string(n) + ".yaml";
    const std::string out = dir + "/out" + std::to_string(n++);
    Write(config, std::string("scenario:\n  ") + c.scenario + "\n");
    std::string err;
    EXPECT_EQ(RunT3tune("simulate --config " + config + " --out " + out, &err), 2) << c.scenario << "\n" << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.scenario << "\n" << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(out)) << c.scenario;
  }
  EXPECT_GE(n, 10);
}

// simulate writes the robot's pose beside z, and a tuned.json carries its scenario (so simulate --params
// runs the plant and reference it was tuned on).
TEST(ScenarioCli, SimulateWritesThePoseAndAcceptsEveryKind) {
  const std::string dir = Dir();
  Write(dir + "/path.csv", "t,x,y\n0,0,0\n4,4,0.5\n8,8,2\n12,12,2\n");
  Write(dir + "/lane.yaml",
        "scenario:\n  plant: {kind: expression, F: '0.8*sin(z1) + 0.3*z2^2', d: 'sin(0.1*_pi*t)'}\n"
        "  reference: {kind: table, file: path.csv}\n  initial_pose: {x: 0, y: 0.3, theta: 0}\n  t_final: 8\n");
  std::string err;
  ASSERT_EQ(RunT3tune("simulate --config " + dir + "/lane.yaml --out " + dir + "/lane", &err), 0) << err;
  std::ifstream f(dir + "/lane/trajectory.csv");
  std::string header;
  std::getline(f, header);
  EXPECT_NE(header.find(",x,y,theta,v,omega,xd,yd,thetad"), std::string::npos) << header;
}

// A tuned result carries its scenario through export: simulate --params on the parameter file (no config)
// runs the lane change on the formula plant it was tuned on, not the case study.
TEST(ScenarioCli, TunedScenarioTravelsThroughExportToSimulate) {
  const std::string dir = Dir();
  const std::string spec = std::string(T3TUNE_SOURCE_DIR) + "/tuning/lane_change.yaml";
  std::string err;
  ASSERT_EQ(RunT3tune("tune --spec " + spec + " --max-evaluations 2 --threads 2 --quiet --out " + dir + "/tune", &err),
            0) << err;
  ASSERT_EQ(RunT3tune("export --params " + dir + "/tune/tuned.json --out " + dir + "/export --name lane", &err), 0)
      << err;
  for (const std::string params : {dir + "/tune/tuned.json", dir + "/export/lane_params.json"}) {
    const std::string out = dir + "/sim_" + std::to_string(params.size());
    ASSERT_EQ(RunT3tune("simulate --params " + params + " --out " + out, &err), 0) << err;
    std::ifstream f(out + "/summary.json");
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string summary = ss.str();
    EXPECT_NE(summary.find("\"lane_change\""), std::string::npos) << params;
    EXPECT_NE(summary.find("0.8*sin(z1)"), std::string::npos) << params;
  }
}

// A lane change on a formula plant: tuning lowers the mean cost by at least 30 % from the default gains.
TEST(ScenarioTuning, LaneChangeOnAnExpressionPlantTunes) {
  TuningSpec spec = ReadTuningSpec(std::string(T3TUNE_SOURCE_DIR) + "/tuning/lane_change.yaml");
  ASSERT_EQ(spec.scenarios.size(), 6u);
  spec.options.max_evaluations = 80;
  spec.options.num_threads = 2;
  spec.options.show_progress = false;
  RolloutProblem problem(spec);
  TuneSummary summary;
  Tune(spec.options, &problem, &summary);
  EXPECT_LE(summary.best.cost, 0.7 * summary.initial.cost)
      << "initial " << summary.initial.cost << " best " << summary.best.cost;
  std::printf("lane change: cost %.4f -> %.4f\n", summary.initial.cost, summary.best.cost);
}

}  // namespace
}  // namespace t3tune
