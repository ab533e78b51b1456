#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>  // getpid: CTest runs tests as parallel processes, each needs its own file

#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/json_file.hpp"

namespace t3tune {
namespace {

const std::string kConfigs = std::string(T3TUNE_TEST_DATA_DIR) + "/configs";

int RunT3tune(const std::string& args, std::string* err) {
  const std::string err_path = testing::TempDir() + "/simulate_err_" + std::to_string(getpid()) + ".txt";
  const int status = std::system((std::string(T3TUNE_BINARY) + " " + args + " > /dev/null 2> " + err_path).c_str());
  std::ifstream f(err_path);
  std::stringstream ss;
  ss << f.rdbuf();
  *err = ss.str();
  return WEXITSTATUS(status);
}

TEST(SimulateCommand, WritesTrajectoryAndSummary) {
  const std::string dir = testing::TempDir() + "/simulate_short";
  std::string err;
  ASSERT_EQ(RunT3tune("simulate --config " + kConfigs + "/short.yaml --out " + dir, &err), 0) << err;
  const nlohmann::json s = ReadJsonFile(dir + "/summary.json");
  for (const char* key : {"tracking_rmse", "estimation_rmse", "energy", "peak_u", "saturated_fraction",
                          "total_variation", "final_error", "diverged", "preset", "integrator"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["preset"], "default");
  EXPECT_EQ(s["integrator"], "rk4");
  EXPECT_EQ(s["diverged"], false);
  EXPECT_EQ(s["controller"]["gains"]["mu"], 500.0);
  const CsvTable t = ReadCsv(dir + "/trajectory.csv");
  EXPECT_EQ(t.NumRows(), 1001u);
  EXPECT_GE(t.FindColumn("F_true"), 0);
  // --preset overrides the file; --params applies gains by name.
  const std::string params = testing::TempDir() + "/simulate_params.json";
  std::ofstream(params) << R"({"gains": {"eta": 0.2}})";
  ASSERT_EQ(RunT3tune("simulate --config " + kConfigs + "/short.yaml --preset paper --params " + params + " --out " + dir,
                &err), 0) << err;
  const nlohmann::json p = ReadJsonFile(dir + "/summary.json");
  EXPECT_EQ(p["preset"], "paper");
  EXPECT_EQ(p["controller"]["gains"]["eta"], 0.2);
}

TEST(SimulateCommand, BadInputIsOneLineAndExit2) {
  const std::string dir = testing::TempDir() + "/simulate_bad";
  std::string err;
  EXPECT_EQ(RunT3tune("simulate --config " + kConfigs + "/bad_unknown_key.yaml --out " + dir, &err), 2);
  EXPECT_EQ(err.rfind("t3tune: error: " + kConfigs + "/bad_unknown_key.yaml:3: scenario.integrater: unknown key", 0), 0u)
      << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1);
  EXPECT_EQ(RunT3tune("simulate --config " + kConfigs + "/bad_gain_range.yaml --out " + dir, &err), 2);
  EXPECT_NE(err.find("controller.gains.eta: gain 'eta' = -2 out of range"), std::string::npos) << err;
  EXPECT_EQ(RunT3tune("simulate --config " + kConfigs + "/bad_type.yaml --out " + dir, &err), 2);
  EXPECT_NE(err.find("scenario.t_final: expected a number"), std::string::npos) << err;
  EXPECT_EQ(RunT3tune("simulate --preset best --out " + dir, &err), 2);
  std::ifstream probe(dir + "/summary.json");
  EXPECT_FALSE(probe.good());  // nothing written on error
}

}  // namespace
}  // namespace t3tune
