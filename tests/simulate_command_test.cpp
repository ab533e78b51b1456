#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>  // getpid: CTest runs tests as parallel processes, each needs its own file

#include <filesystem>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/trajectory.hpp"
#include "workflows/simulate_job.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/json_file.hpp"
#include "tune_cli_support.hpp"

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

// A scenario that stays bounded for any horizon (no plant nonlinearity, a straight line to track); the case
// study's reference grows like e^t and ends as diverged within a minute.
const char* kBoundedScenario = "scenario:\n  plant: {kind: expression, F: \"0\"}\n  reference: {kind: line}\n";

// simulate streams trajectory.csv: at T = 1000 s (10^6 steps of 1 ms, about 240 MB of CSV) the program's peak
// resident memory stays under 50 MB; the in-memory trajectory and its CSV text took hundreds of MB.
// Runs `simulate` of the bounded scenario for T_FINAL seconds into DIR/out; its peak resident memory in MB.
double SimulatePeakMegabytes(const std::string& dir, const std::string& t_final) {
  WriteFileAtomic(dir + "/long.yaml", std::string(kBoundedScenario) + "  t_final: " + t_final + "\n");
  const pid_t pid = test::Spawn({"simulate", "--config", dir + "/long.yaml", "--out", dir + "/out"}, dir);
  int status = 0;
  struct rusage usage {};
  EXPECT_EQ(::wait4(pid, &status, 0, &usage), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ReadFileToString(dir + "/stderr.txt");
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

TEST(SimulateCommand, ThousandSecondsStreamUnderFiftyMegabytes) {
  const std::string dir = test::FreshDir("t3tune_simulate_command_test", "long");
#ifdef __SANITIZE_ADDRESS__
  // ASan's shadow memory and allocator have a footprint of their own, and its quarantine keeps up to 256 MB
  // of freed blocks: the absolute bound says nothing there. The sanitizer build checks what the bound stands
  // for, memory independent of T (the in-memory trajectory alone was hundreds of MB at 1000 s): with the
  // quarantine off for the child, 1000 s peaks within 10 MB of 10 s.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string saved = asan ? asan : "";
  ::setenv("ASAN_OPTIONS", (saved + ":quarantine_size_mb=0").c_str(), 1);
  const double short_peak_mb = SimulatePeakMegabytes(dir, "10");
  const double peak_mb = SimulatePeakMegabytes(dir, "1000");
  ::setenv("ASAN_OPTIONS", saved.c_str(), 1);
  EXPECT_LT(peak_mb, short_peak_mb + 10.0) << "10 s: " << short_peak_mb << " MB";
#else
  const double peak_mb = SimulatePeakMegabytes(dir, "1000");
  EXPECT_LT(peak_mb, 50.0);
#endif
  EXPECT_EQ(ReadJsonFile(dir + "/out/summary.json").at("diverged"), false);
  // Every grid point 0, 1 ms, ..., 1000 s is a row (counted without loading the file).
  std::ifstream in(dir + "/out/trajectory.csv");
  std::string line, last;
  size_t lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    last.swap(line);
  }
  EXPECT_EQ(lines, 1000002u);  // the header and 1 000 001 rows
  EXPECT_EQ(last.rfind("1000,", 0), 0u) << last.substr(0, 40);
  std::filesystem::remove_all(dir);
}

// The streamed file has the bytes of the in-memory form (FormatCsv(TrajectoryToCsv(...))), sigma3's
// derivative of the sigma2 series included.
TEST(SimulateCommand, StreamedTrajectoryEqualsTheInMemoryOne) {
  const std::string dir = test::FreshDir("t3tune_simulate_command_test", "same_bytes");
  ASSERT_EQ(test::RunProgram({"simulate", "--config", kConfigs + "/short.yaml", "--out", dir + "/out"}, dir), 0)
      << ReadFileToString(dir + "/stderr.txt");
  const SimConfig config = ReadSimConfig(kConfigs + "/short.yaml");
  Trajectory trajectory;
  RunSimulateJob(config, &trajectory);
  EXPECT_EQ(ReadFileToString(dir + "/out/trajectory.csv"), FormatCsv(TrajectoryToCsv(trajectory)));
}

}  // namespace
}  // namespace t3tune
