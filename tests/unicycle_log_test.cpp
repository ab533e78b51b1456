// A log in robot coordinates (`identify --frame unicycle`): converting the committed chained-form log to
// poses and unicycle inputs and back gives the same model as identifying from the chained log directly.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/io/unicycle_log.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

CsvTable ToRobotCoordinates(const CsvTable& chained, const RobotChart& chart, bool wheels) {
  CsvTable out;
  const size_t n = chained.NumRows();
  std::vector<double> x(n), y(n), th(n), a(n), b(n);
  for (size_t k = 0; k < n; ++k) {
    const double z[3] = {chained.Column("z1", "")[k], chained.Column("z2", "")[k], chained.Column("z3", "")[k]};
    const double u[2] = {chained.Column("u1", "")[k], chained.Column("u2", "")[k]};
    const Pose p = chart.ChainedToPose(z);
    double v, omega;
    chart.ChainedToUnicycle(z, u, &v, &omega);
    x[k] = p.x;
    y[k] = p.y;
    th[k] = p.theta;
    // wheels of radius 0.05 m, 0.3 m apart: wr - wl = omega track / r, wr + wl = 2 v / r
    a[k] = wheels ? (v - omega * 0.15) / 0.05 : v;
    b[k] = wheels ? (v + omega * 0.15) / 0.05 : omega;
  }
  out.AddColumn("t", chained.Column("t", ""));
  out.AddColumn("x", x);
  out.AddColumn("y", y);
  out.AddColumn("theta", th);
  out.AddColumn(wheels ? "wl" : "v", a);
  out.AddColumn(wheels ? "wr" : "omega", b);
  out.AddColumn("F_true", chained.Column("F_true", ""));
  return out;
}

TEST(UnicycleLog, ConversionRoundTripsTheChainedLog) {
  const CsvTable chained = ReadCsv(std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.csv");
  for (bool wheels : {false, true}) {
    UnicycleLogOptions o;
    o.wheel_speeds = wheels;
    o.wheel_radius = 0.05;
    o.track_width = 0.3;
    const CsvTable back = UnicycleLogToChained(ToRobotCoordinates(chained, XChart(), wheels), "robot.csv", o);
    ASSERT_EQ(back.names, (std::vector<std::string>{"t", "z1", "z2", "z3", "u1", "u2", "F_true"}));
    double worst = 0.0;
    for (const char* c : {"z1", "z2", "z3", "u1", "u2"}) {
      for (size_t k = 0; k < chained.NumRows(); ++k) {
        worst = std::max(worst, std::fabs(back.Column(c, "")[k] - chained.Column(c, "")[k]));
      }
    }
    EXPECT_LT(worst, 1e-12) << (wheels ? "wheels" : "v, omega");
  }
  CsvTable bad = ToRobotCoordinates(chained, XChart(), false);
  bad.columns[3][5] = 2.0;  // theta beyond pi/2 in row 6
  try {
    UnicycleLogToChained(bad, "robot.csv", UnicycleLogOptions());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "robot.csv:7: theta outside the x-chart's domain |theta| < pi/2");
  }
}

TEST(UnicycleLog, IdentifyFromRobotCoordinatesGivesTheChainedModel) {
  const std::string dir = testing::TempDir() + "/unicycle_log_" + std::to_string(getpid());
  fs::create_directories(dir);
  const std::string chained_path = std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.csv";
  WriteCsvAtomic(dir + "/robot.csv", ToRobotCoordinates(ReadCsv(chained_path), XChart(), false));
  const std::string bin = T3TUNE_BINARY;
  const std::string common = " --type t1 --mfs 2 --max-iterations 20 > /dev/null 2>&1";
  ASSERT_EQ(std::system((bin + " identify --data " + chained_path + " --out " + dir + "/a.json" + common).c_str()), 0);
  ASSERT_EQ(std::system((bin + " identify --frame unicycle --data " + dir + "/robot.csv --out " + dir + "/b.json" +
                         common).c_str()), 0);
  const FlsModel a = ReadModelFile(dir + "/a.json"), b = ReadModelFile(dir + "/b.json");
  ASSERT_EQ(a.upper_rules.size(), b.upper_rules.size());
  for (size_t r = 0; r < a.upper_rules.size(); ++r) EXPECT_NEAR(a.upper_rules[r], b.upper_rules[r], 1e-6) << r;
  EXPECT_NE(std::system((bin + " identify --frame unicycle --chart polar --data " + dir + "/robot.csv --out " + dir +
                         "/c.json > /dev/null 2>&1").c_str()), 0);
  EXPECT_FALSE(fs::exists(dir + "/c.json"));
}

}  // namespace
}  // namespace t3tune
