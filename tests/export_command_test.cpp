// `t3tune export` (docs/deploy.md; docs/formats.md#trajectory-csv): the files it writes, that export -> load -> simulate reproduces the
// original run byte for byte, and one-line refusals (exit 2, nothing written) of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "t3tune/deploy/c_toolchain.hpp"
#include "t3tune/deploy/controller_c_generator.hpp"
#include "t3tune/deploy/parameter_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/rollout.hpp"

namespace t3tune {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A controller that differs from every preset default, so a file that silently fell back would show.
ParameterFile TunedLookingFile() {
  ParameterFile pf;
  pf.controller = MakeControllerConfig(ControllerPreset::kDefault);
  pf.controller.gains.Set("eta", 0.37);
  pf.controller.gains.Set("mu", 7.25);
  pf.controller.gains.Set("q0", 2.5);
  pf.controller.sigma_dot_source = SigmaDotSource::kFiltered;
  FlsModel m = pf.controller.estimator.model;
  for (size_t l = 0; l < m.upper_rules.size(); ++l) {
    m.upper_rules[l] = 0.01 * static_cast<double>(l) - 0.1;
    m.lower_rules[l] = -0.02 * static_cast<double>(l) + 0.2;
  }
  pf.controller.SetEstimatorModel(m);
  pf.provenance.date = "2025-06-01T12:00:00Z";
  pf.provenance.spec = "tuning/example.yaml";
  pf.provenance.seed = 3;
  pf.provenance.cost = 0.987;
  return pf;
}

std::string TrajectoryBytes(const ControllerConfig& config, const Scenario& scenario) {
  RolloutWorkspace ws(config);
  Trajectory trajectory;
  Simulate(config, scenario, &ws, &trajectory);
  return FormatCsv(TrajectoryToCsv(trajectory));
}

class ExportCommandTest : public ::testing::Test {
 protected:
  // A private directory per test (mkdtemp), so concurrent runs from several build trees cannot collide.
  void SetUp() override { dir_ = std::make_unique<ScratchDirectory>("t3tune-export-test"); }
  std::string Path(const std::string& name) const { return dir_->path() + "/" + name; }
  ProgramResult Export(std::vector<std::string> args) {
    args.insert(args.begin(), {T3TUNE_BINARY, "export"});
    return RunProgram(args);
  }
  std::unique_ptr<ScratchDirectory> dir_;
};

TEST_F(ExportCommandTest, WritesTheParameterFileAndTheGeneratorsCode) {
  const ParameterFile pf = TunedLookingFile();
  WriteParameterFile(Path("in.json"), pf);
  const ProgramResult r = Export({"--params", Path("in.json"), "--out", Path("out"), "--name", "robot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The parameter file comes back identical (provenance included); the C is what the generator makes of it.
  std::string difference;
  EXPECT_TRUE(SameParameterFile(ReadParameterFile(Path("out/robot_params.json")), pf, &difference)) << difference;
  EXPECT_EQ(Slurp(Path("out/robot_params.json")), Slurp(Path("in.json")));
  const std::string header = Slurp(Path("out/robot.h")), source = Slurp(Path("out/robot.c"));
  CCodeOptions options;
  options.name = "robot";
  const CCode expected = GenerateControllerC(pf.controller, options);
  EXPECT_EQ(source, expected.Source());
  EXPECT_NE(header.find("tuned with tuning/example.yaml, seed 3, cost 0.987"), std::string::npos) << header;
  EXPECT_NE(header.find("int robot_step(robot_state* state, robot_real t, const robot_real z[3]"), std::string::npos);
  // And it builds as a deployment would build it.
  CompileCObject(CToolchain(), Path("out/robot.c"), Path("out/robot.o"));
}

TEST_F(ExportCommandTest, ExportLoadSimulateGivesTheSameTrajectoryBytes) {
  const ParameterFile pf = TunedLookingFile();
  WriteParameterFile(Path("in.json"), pf);
  ASSERT_EQ(Export({"--params", Path("in.json"), "--out", Path("out"), "--name", "ctrl"}).exit_code, 0);
  const ControllerConfig loaded = LoadParameterFile(Path("out/ctrl_params.json"));
  for (double noise : {0.0, 0.02}) {
    Scenario scenario;
    scenario.measurement_noise_variance = scenario.process_noise_variance = noise;
    const std::string original = TrajectoryBytes(pf.controller, scenario);
    EXPECT_GT(original.size(), 1000000u);  // 10 001 rows of 30 columns
    EXPECT_EQ(TrajectoryBytes(loaded, scenario), original) << "noise " << noise;
  }
}

// Through the programs: export a controller, then `t3tune simulate --params` of the exported parameter file
// must write the same trajectory.csv as simulating the original. Enabled once cmd_simulate.cpp reads parameter
// files (IsParameterFile / ParameterFileFromJson, see docs/deploy.md); until then --params takes only
// {"gains": ...} and this test cannot pass.
TEST_F(ExportCommandTest, SimulateRunsTheExportedParameterFileByteForByte) {
  for (const char* preset : {"default", "paper"}) {
    SCOPED_TRACE(preset);
    const std::string a = Path(std::string("a_") + preset), b = Path(std::string("b_") + preset);
    ASSERT_EQ(RunProgram({T3TUNE_BINARY, "simulate", "--preset", preset, "--out", a}).exit_code, 0);
    ASSERT_EQ(Export({"--preset", preset, "--out", Path("e"), "--name", preset}).exit_code, 0);
    const ProgramResult r =
        RunProgram({T3TUNE_BINARY, "simulate", "--params", Path("e/") + preset + "_params.json", "--out", b});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(Slurp(b + "/trajectory.csv"), Slurp(a + "/trajectory.csv"));
  }
}

TEST_F(ExportCommandTest, PresetsExportAndHeaderOnlyFloatBuildsInCAndCxx) {
  const ProgramResult r =
      Export({"--preset", "paper", "--out", Path("out"), "--name", "paper_ctrl", "--precision", "float", "--header-only"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(std::filesystem::exists(Path("out/paper_ctrl.c")));
  const std::string header = Slurp(Path("out/paper_ctrl.h"));
  EXPECT_NE(header.find("typedef float paper_ctrl_real;"), std::string::npos);
  std::string difference;
  EXPECT_TRUE(SameControllerConfig(LoadParameterFile(Path("out/paper_ctrl_params.json")),
                                   MakeControllerConfig(ControllerPreset::kPaper), &difference))
      << difference;
  std::ofstream(Path("out/main.c")) << "#define paper_ctrl_IMPLEMENTATION\n#include \"paper_ctrl.h\"\n"
                                       "int main(void) {\n  paper_ctrl_state s;\n  paper_ctrl_reference r;\n"
                                       "  paper_ctrl_real z[3] = {1.0f, 0.0f, 1.0f}, u[2];\n  int i;\n"
                                       "  for (i = 0; i < 3; ++i) r.zd[i] = r.zd_dot[i] = 0.0f;\n"
                                       "  r.ud[0] = r.ud[1] = 1.0f;\n  r.ud_dot[0] = -5.0f;\n  r.ud_dot[1] = -2.0f;\n"
                                       "  paper_ctrl_init(&s);\n  paper_ctrl_step(&s, 0.0f, z, &r, u, NULL);\n"
                                       "  return u[0] == u[0] ? 0 : 1;\n}\n";
  for (const std::vector<std::string>& compiler :
       {std::vector<std::string>{"cc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror"},
        std::vector<std::string>{"c++", "-x", "c++", "-std=c++11", "-pedantic", "-Wall", "-Wextra", "-Werror"}}) {
    std::vector<std::string> argv = compiler;
    argv.insert(argv.end(), {Path("out/main.c"), "-o", Path("out/main"), "-lm"});
    const ProgramResult build = RunProgram(argv);
    ASSERT_EQ(build.exit_code, 0) << build.output;
    EXPECT_EQ(RunProgram({Path("out/main")}).exit_code, 0) << compiler[0];
  }
}

TEST_F(ExportCommandTest, AcceptsTheTunedFileOfTheTuneCommand) {
  // tuned.json as `t3tune tune` writes it (tune/tune_outputs.hpp): the full controller under "controller".
  const ParameterFile pf = TunedLookingFile();
  const nlohmann::json tuned = {
      {"format", "t3tune-tuned/1"},
      {"gains", {{"eta", 0.37}}},
      {"controller", ControllerConfigToJson(pf.controller)},
      {"provenance",
       {{"tool", "t3tune"}, {"version", "0.1.0"}, {"spec", "tuning/s.yaml"}, {"config", "c.yaml"},
        {"algorithm", "bobyqa"}, {"seed", 9}, {"best_cost", 0.5}, {"initial_cost", 0.9}}}};
  std::ofstream(Path("tuned.json")) << tuned.dump(2);
  const ProgramResult r = Export({"--params", Path("tuned.json"), "--out", Path("out"), "--name", "t"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const ParameterFile back = ReadParameterFile(Path("out/t_params.json"));
  std::string difference;
  EXPECT_TRUE(SameControllerConfig(back.controller, pf.controller, &difference)) << difference;
  EXPECT_EQ(back.provenance.spec, "tuning/s.yaml");
  EXPECT_EQ(back.provenance.seed, std::optional<std::uint64_t>(9));
  EXPECT_EQ(back.provenance.cost, std::optional<double>(0.5));
}

TEST_F(ExportCommandTest, BadInputIsOneLineExit2AndWritesNothing) {
  WriteParameterFile(Path("ok.json"), TunedLookingFile());
  nlohmann::json j = nlohmann::json::parse(Slurp(Path("ok.json")));
  j["format"] = "t3tune-params/9";
  std::ofstream(Path("v9.json")) << j.dump();
  j = nlohmann::json::parse(Slurp(Path("ok.json")));
  j["controller"]["gains"].erase("mu");
  std::ofstream(Path("nomu.json")) << j.dump();
  struct Case {
    std::vector<std::string> args;
    std::string fragment;
  };
  const std::vector<Case> cases = {
      {{"--params", Path("v9.json"), "--out", Path("out")}, Path("v9.json") + ": format: expected \"t3tune-params/1\""},
      {{"--params", Path("nomu.json"), "--out", Path("out")}, Path("nomu.json") + ": controller.gains.mu: missing"},
      {{"--params", Path("absent.json"), "--out", Path("out")}, Path("absent.json") + ": cannot open"},
      {{"--params", Path("ok.json"), "--out", Path("out"), "--name", "9lives"}, "--name: '9lives'"},
      {{"--params", Path("ok.json"), "--out", Path("out"), "--precision", "half"}, "--precision: 'half'"},
      {{"--params", Path("ok.json"), "--preset", "paper", "--out", Path("out")}, "exactly one of --params and --preset"},
      {{"--preset", "fast", "--out", Path("out")}, "--preset: 'fast'"},
  };
  for (const Case& c : cases) {
    const ProgramResult r = Export(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.output.rfind("t3tune: error: ", 0), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(Path("out"))) << "something was written for " << c.fragment;
  }
}

}  // namespace
}  // namespace t3tune
