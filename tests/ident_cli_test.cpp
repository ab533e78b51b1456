// End to end through the program: generate-log -> identify (model file + report) -> eval reads the model.
#include <gtest/gtest.h>

#include <filesystem>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune {
namespace {

int RunTool(const std::string& args, const std::string& out_path) {
  const int raw = std::system((std::string(T3TUNE_BINARY) + " " + args + " >" + out_path + " 2>&1").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// identify accepts its own generator's log however long it is (times past 1e4 s used to collide).
TEST(IdentCli, IdentifiesAGeneratedLogPastTenThousandSeconds) {
  const std::string dir = ::testing::TempDir() + "ident_cli_long/";
  std::filesystem::create_directories(dir);
  const std::string log = dir + "log.csv", stdout_path = dir + "stdout.txt";
  ASSERT_EQ(RunTool("generate-log --out " + log + " --experiments 6 --gap-seconds 20000 --seed 5", stdout_path), 0)
      << ReadFileToString(stdout_path);
  ASSERT_GT(ReadCsv(log).Column("t", log).back(), 1e5);
  EXPECT_EQ(RunTool("identify --data " + log + " --out " + dir + "model.json --type t1 --inputs z1,z2,z3 --mfs 2,2,2"
                    " --max-iterations 3",
                    stdout_path),
            0)
      << ReadFileToString(stdout_path);
  EXPECT_NO_THROW(ReadModelFile(dir + "model.json"));
}

TEST(IdentCli, GenerateIdentifyEval) {
  const std::string dir = ::testing::TempDir() + "ident_cli/";
  const std::string log = dir + "log.csv", model = dir + "model.json", report = dir + "report.json";
  const std::string stdout_path = ::testing::TempDir() + "ident_cli_stdout.txt";
  ASSERT_EQ(RunTool("generate-log --out " + log + " --experiments 12 --seed 4 --process-variance 0.05", stdout_path), 0);
  ASSERT_EQ(RunTool("identify --data " + log + " --out " + model + " --report " + report +
                    " --type t2 --inputs z1,z2,z3,t --mfs 2,3,2,3 --threads 2 --max-iterations 20",
                stdout_path),
            0)
      << ReadFileToString(stdout_path);
  const std::string printed = ReadFileToString(stdout_path);
  EXPECT_NE(printed.find("Ceres Solver Report"), std::string::npos) << printed;
  EXPECT_NE(printed.find("RMSE vs F_true"), std::string::npos) << printed;

  const FlsModel m = ReadModelFile(model);  // full validation (docs/formats.md#model-file)
  EXPECT_EQ(m.type, FlsType::kT2);
  ASSERT_EQ(m.inputs.size(), 4u);
  EXPECT_EQ(m.inputs[3].name, "t");
  EXPECT_EQ(m.NumRules(), 36);
  const nlohmann::json r = ReadJsonFile(report);
  EXPECT_EQ(r["type"], "t2");
  EXPECT_EQ(r["derivatives"], "analytic");  // the default Jacobian
  EXPECT_EQ(r["samples"]["total"].get<int>(), r["samples"]["train"].get<int>() + r["samples"]["validation"].get<int>());
  EXPECT_GT(r["solver"]["iterations"].get<int>(), 0);
  const double val_truth = r["rmse"]["validation_truth"].get<double>();
  EXPECT_GT(val_truth, 0.0);
  EXPECT_LT(val_truth, 1.0);

  // A bad --derivatives value is an input error (exit 2) naming the choices, and nothing is written.
  EXPECT_EQ(RunTool("identify --data " + log + " --out " + dir + "bad.json --derivatives jets", stdout_path), 2);
  EXPECT_NE(ReadFileToString(stdout_path).find("--derivatives: expected analytic, automatic or numeric, got 'jets'"),
            std::string::npos)
      << ReadFileToString(stdout_path);
  EXPECT_FALSE(std::ifstream(dir + "bad.json").good());

  // eval on log rows reproduces the library's evaluation of the written model.
  const CsvTable table = ReadCsv(log);
  CsvTable points;
  for (const char* name : {"z1", "z2", "z3", "t"}) {
    const auto& c = table.Column(name, log);
    points.AddColumn(name, std::vector<double>(c.begin(), c.begin() + 50));
  }
  WriteCsvAtomic(dir + "points.csv", points);
  ASSERT_EQ(RunTool("eval --model " + model + " --points " + dir + "points.csv --out " + dir + "values.csv", stdout_path), 0);
  const CsvTable values = ReadCsv(dir + "values.csv");
  const auto& y = values.Column("y", "values.csv");
  FlsEvaluator eval(m);
  for (size_t k = 0; k < 50; ++k) {
    const double x[4] = {points.columns[0][k], points.columns[1][k], points.columns[2][k], points.columns[3][k]};
    EXPECT_DOUBLE_EQ(y[k], eval.Evaluate(x)) << k;
  }
}

}  // namespace
}  // namespace t3tune
