#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>  // getpid: CTest runs tests as parallel processes, each needs its own file

#include "t3tune/core/csv_table.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/sim/open_loop.hpp"

namespace t3tune {
namespace {

int RunT3tune(const std::string& args, std::string* err) {
  const std::string err_path = testing::TempDir() + "/replay_err_" + std::to_string(getpid()) + ".txt";
  const int status = std::system((std::string(T3TUNE_BINARY) + " " + args + " > /dev/null 2> " + err_path).c_str());
  std::ifstream f(err_path);
  std::stringstream ss;
  ss << f.rdbuf();
  *err = ss.str();
  return WEXITSTATUS(status);
}

// The command writes the library's open-loop solution (case study, z(0) = [1, 0, 1]) at every input time,
// and RK4 and CVODE (chosen by a config) agree on it.
TEST(ReplayCommand, MatchesTheLibraryAndCvode) {
  const std::string in = testing::TempDir() + "/replay_in.csv";
  {
    std::ofstream f(in);
    f << "t,u1,u2\n";
    for (int k = 0; k <= 40; ++k) f << k * 0.05 << "," << std::sin(0.3 * k) << "," << 0.2 * std::cos(0.5 * k) << "\n";
  }
  const std::string out = testing::TempDir() + "/replay_out.csv";
  std::string err;
  ASSERT_EQ(RunT3tune("replay --inputs " + in + " --out " + out, &err), 0) << err;
  const CsvTable u = ReadCsv(in), z = ReadCsv(out);
  ASSERT_EQ(z.names, (std::vector<std::string>{"t", "z1", "z2", "z3"}));
  ASSERT_EQ(z.NumRows(), 41u);
  const double z0[3] = {1.0, 0.0, 1.0};
  const OpenLoopResult r =
      SimulateOpenLoop(*CaseStudyPlant(), z0, u.Column("t", ""), u.Column("u1", ""), u.Column("u2", ""), OpenLoopOptions());
  for (size_t k = 0; k < z.NumRows(); ++k) {
    EXPECT_EQ(z.Column("z3", "")[k], r.z[k][2]);
  }
  const std::string cfg = testing::TempDir() + "/replay_cvode.yaml";
  std::ofstream(cfg) << "scenario: {integrator: cvode}\n";
  const std::string out2 = testing::TempDir() + "/replay_out2.csv";
  ASSERT_EQ(RunT3tune("replay --inputs " + in + " --config " + cfg + " --out " + out2, &err), 0) << err;
  const CsvTable z2 = ReadCsv(out2);
  for (size_t k = 0; k < z.NumRows(); ++k) {
    EXPECT_NEAR(z2.Column("z3", "")[k], z.Column("z3", "")[k], 1e-6 * std::max(1.0, std::fabs(z.Column("z3", "")[k])));
  }
}

TEST(ReplayCommand, MissingColumnIsExit2) {
  std::string err;
  const std::string out = testing::TempDir() + "/replay_bad_out.csv";
  EXPECT_EQ(RunT3tune("replay --inputs " + std::string(T3TUNE_TEST_DATA_DIR) + "/configs/bad_replay_inputs.csv --out " + out,
                &err), 2);
  EXPECT_NE(err.find("missing column 'u2'"), std::string::npos) << err;
  std::ifstream probe(out);
  EXPECT_FALSE(probe.good());
}

}  // namespace
}  // namespace t3tune
