// `t3tune eval` end to end: the program run as a user runs it (T3TUNE_BINARY), outputs in a temporary directory.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune {
namespace {

const std::string kModels = std::string(T3TUNE_TEST_DATA_DIR) + "/models/";

class EvalCommand : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("t3tune_eval_" + std::to_string(::getpid()) + "_" + testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string File(const std::string& name) const { return (dir_ / name).string(); }

  static std::string Slurp(const std::string& path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }

  // Runs `t3tune ARGS`; returns the exit status, stdout and stderr.
  int Run(const std::string& args, std::string* out, std::string* err) const {
    const std::string out_path = File("stdout.txt"), err_path = File("stderr.txt");
    const int status =
        std::system((std::string(T3TUNE_BINARY) + " " + args + " > " + out_path + " 2> " + err_path).c_str());
    *out = Slurp(out_path);
    *err = Slurp(err_path);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::filesystem::path dir_;
};

// Points with the model's inputs in another order and an extra column, values that need 17 digits.
std::string WritePoints(const std::string& path, int rows) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  std::ofstream f(path);
  f.precision(17);
  f << "e3,t,e1\n";
  for (int r = 0; r < rows; ++r) f << u(rng) << "," << r * 0.1 << "," << u(rng) / 3.0 << "\n";
  f << "0,99,-1\n";  // exactly at centres
  return path;
}

TEST_F(EvalCommand, RepeatsTheInputColumnsAndAddsYAtFullPrecision) {
  const std::string model = kModels + "valid_t3.json";
  const std::string points = WritePoints(File("points.csv"), 50);
  std::string out, err;
  ASSERT_EQ(Run("eval --model " + model + " --points " + points + " --out " + File("y.csv"), &out, &err), 0) << err;
  const CsvTable in = ReadCsv(points), result = ReadCsv(File("y.csv"));
  ASSERT_EQ(result.names, (std::vector<std::string>{"e3", "t", "e1", "y"}));
  ASSERT_EQ(result.NumRows(), in.NumRows());
  FlsEvaluator eval(ReadModelFile(model));
  for (size_t r = 0; r < in.NumRows(); ++r) {
    for (size_t c = 0; c < 3; ++c) EXPECT_EQ(result.columns[c][r], in.columns[c][r]);  // bit-exact copies
    const double x[2] = {in.Column("e1", "")[r], in.Column("e3", "")[r]};  // model order: e1, e3
    EXPECT_EQ(result.Column("y", "")[r], eval.Evaluate(x)) << "row " << r;   // y round-trips exactly
  }
  // Without --out the same table goes to standard output.
  ASSERT_EQ(Run("eval --model " + model + " --points " + points, &out, &err), 0) << err;
  EXPECT_EQ(out, Slurp(File("y.csv")));
}

TEST_F(EvalCommand, T1ModelMatchesTheLibrary) {
  const std::string model = kModels + "valid_t1.json";
  const std::string points = WritePoints(File("points.csv"), 20);
  std::string out, err;
  ASSERT_EQ(Run("eval --model " + model + " --points " + points + " --out " + File("y.csv"), &out, &err), 0) << err;
  const CsvTable in = ReadCsv(points), result = ReadCsv(File("y.csv"));
  FlsEvaluator eval(ReadModelFile(model));
  for (size_t r = 0; r < in.NumRows(); ++r) {
    const double x[2] = {in.Column("e1", "")[r], in.Column("e3", "")[r]};
    EXPECT_EQ(result.Column("y", "")[r], eval.Evaluate(x));
  }
}

// Every malformed model file: exit status 2, one line on stderr naming the file and the key, no output file.
TEST_F(EvalCommand, MalformedModelsExitWithStatus2AndOneLine) {
  const std::string points = WritePoints(File("points.csv"), 3);
  std::ifstream table(kModels + "expected_errors.txt");
  std::string line;
  int cases = 0;
  while (std::getline(table, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::string file = line.substr(0, line.find('\t')), expected = line.substr(line.find('\t') + 1);
    std::string out, err;
    EXPECT_EQ(Run("eval --model " + kModels + file + " --points " + points + " --out " + File("y.csv"), &out, &err), 2)
        << file;
    EXPECT_EQ(err.rfind("t3tune: error: " + kModels + file + ":", 0), 0u) << err;
    EXPECT_NE(err.find(expected), std::string::npos) << file << ": " << err;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "not one line: " << err;
    EXPECT_FALSE(std::filesystem::exists(File("y.csv")));
    ++cases;
  }
  EXPECT_GE(cases, 10);
}

TEST_F(EvalCommand, MissingInputColumnIsExit2) {
  {
    std::ofstream f(File("points.csv"));
    f << "e1,z\n0.5,1\n";
  }
  std::string out, err;
  EXPECT_EQ(Run("eval --model " + kModels + "valid_t3.json --points " + File("points.csv"), &out, &err), 2);
  EXPECT_NE(err.find(File("points.csv")), std::string::npos) << err;
  EXPECT_NE(err.find("'e3'"), std::string::npos) << err;
}

TEST_F(EvalCommand, PointsWithAYColumnAreRefused) {
  {
    std::ofstream f(File("points.csv"));
    f << "e1,e3,y\n0.5,1,2\n";
  }
  std::string out, err;
  EXPECT_EQ(Run("eval --model " + kModels + "valid_t3.json --points " + File("points.csv"), &out, &err), 2);
  EXPECT_NE(err.find("'y'"), std::string::npos) << err;
}

TEST_F(EvalCommand, HelpHasAnExample) {
  std::string out, err;
  ASSERT_EQ(Run("eval --help", &out, &err), 0);
  EXPECT_NE(out.find("t3tune eval --model"), std::string::npos) << out;
}

}  // namespace
}  // namespace t3tune
