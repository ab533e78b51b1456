// `t3tune compare`: bad input is one line with exit status 2 before any work; a small run writes its table.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/json_file.hpp"

namespace t3tune {
namespace {

int RunT3tune(const std::string& args, std::string* err) {
  const std::string err_path = testing::TempDir() + "/compare_err_" + std::to_string(getpid()) + ".txt";
  const int status = std::system((std::string(T3TUNE_BINARY) + " " + args + " > /dev/null 2> " + err_path).c_str());
  std::ifstream f(err_path);
  std::stringstream ss;
  ss << f.rdbuf();
  *err = ss.str();
  return WEXITSTATUS(status);
}

TEST(Table2CompareCommand, BadInputIsOneLineAndExitStatus2) {
  const std::string out = testing::TempDir() + "/compare_bad_" + std::to_string(getpid());
  std::string err;
  EXPECT_EQ(RunT3tune("compare --out " + out + " --gains fastest", &err), 2);
  EXPECT_NE(err.find("--gains: expected common or tuned, got 'fastest'"), std::string::npos) << err;
  EXPECT_EQ(RunT3tune("compare --out " + out + " --process-intensities -1", &err), 2);
  EXPECT_NE(err.find("intensity must be >= 0"), std::string::npos) << err;
  EXPECT_EQ(RunT3tune("compare --out " + out + " --log /nonexistent/log.csv", &err), 2);
  EXPECT_NE(err.find("/nonexistent/log.csv"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(out));  // nothing written
}

TEST(Table2CompareCommand, SmallRunWritesTheTable) {
  const std::string out = testing::TempDir() + "/compare_small_" + std::to_string(getpid());
  std::string err;
  ASSERT_EQ(RunT3tune("compare --out " + out +
                          " --seeds 3 --horizon 2.5 --process-intensities 0,0.01 --measurement-intensities 1e-6"
                          " --no-plot --threads 2",
                      &err),
            0)
      << err;
  const CsvTable t = ReadCsv(out + "/table2.csv");
  EXPECT_EQ(t.NumRows(), 9u);  // 3 intensities x 3 types
  const nlohmann::json j = ReadJsonFile(out + "/table2.json");
  EXPECT_EQ(j.at("identifications").size(), 3u);
  EXPECT_EQ(j.at("cells").at(0).at("tracking_rmse").at("per_seed").size(), 3u);
  std::filesystem::remove_all(out);
}

TEST(Table2CompareCommand, SensitivityBadInputAndASmallRun) {
  const std::string out = testing::TempDir() + "/compare_sens_" + std::to_string(getpid());
  std::string err;
  EXPECT_EQ(RunT3tune("compare --out " + out + " --sensitivity --sensitivity-cells 'Ts = 2 ms'", &err), 2);
  EXPECT_NE(err.find("unknown sensitivity cell 'Ts = 2 ms'"), std::string::npos) << err;
  EXPECT_EQ(RunT3tune("compare --out " + out + " --sensitivity --gains tuned", &err), 2);
  EXPECT_NE(err.find("common gains only"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(out));  // nothing written
  ASSERT_EQ(RunT3tune("compare --out " + out +
                          " --sensitivity --sensitivity-cells 'base,7 x 7 MFs' --seeds 2 --horizon 2.5"
                          " --process-intensities 0 --measurement-intensities 1e-6 --threads 2",
                      &err),
            0)
      << err;
  const nlohmann::json j = ReadJsonFile(out + "/table2_sensitivity.json");
  ASSERT_EQ(j.at("cells").size(), 2u);
  EXPECT_EQ(j.at("cells").at(1).at("name"), "7 x 7 MFs");
  EXPECT_EQ(j.at("cells").at(1).at("table2").at("identifications").at(0).at("rules"), 49);
  EXPECT_EQ(j.at("cells").at(0).at("table2").at("cells").size(), 6u);  // 2 intensities x 3 types
  EXPECT_TRUE(std::filesystem::exists(out + "/table2_sensitivity.md"));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace t3tune
