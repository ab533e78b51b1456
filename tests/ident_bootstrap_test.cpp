// Bootstrap ensembles (bootstrap_ensemble.hpp): the resample's layout, the same bytes for 1 and 2 threads,
// and a count of 0 refused by the program (one line, exit 2, nothing written).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/wait.h>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/ident/bootstrap_ensemble.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"

namespace t3tune {
namespace {

IdentData RobotData(int experiments) {
  DatasetOptions g;
  g.num_experiments = experiments;
  g.seed = 4;
  const IdentLog log = ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot("smooth"))), "bootstrap log");
  return PrepareIdentData(log, {"z1", "z2", "z3"}, SmoothingDifferentiatorOptions(), IdentSplitOptions());
}

TEST(IdentBootstrap, ResampleRepeatsDrawnBlocksAndValidatesOnTheOthers) {
  const IdentData d = RobotData(6);  // 6 experiments of 0.5 s + 0.1 s gaps: blocks of 0.5 s
  // Block sizes, counted here from the times.
  std::vector<int> size;
  long last = -1;
  for (double t : d.t) {
    const long b = static_cast<long>(std::floor((t - d.t.front()) / 0.5));
    if (b != last) size.push_back(0);
    last = b;
    ++size.back();
  }
  ASSERT_GE(size.size(), 4u);
  const IdentData r = ResampleBlocks(d, 0.5, {2, 0, 2});
  int train = 0, validation = 0;
  for (char v : r.validation) (v ? validation : train) += 1;
  EXPECT_EQ(train, 2 * size[2] + size[0]);
  EXPECT_EQ(validation, d.NumSamples() - size[0] - size[2]);
  // In draw order: block 2, block 0, block 2 again.
  const int first2 = size[0] + size[1];
  EXPECT_EQ(r.y[0], d.y[static_cast<size_t>(first2)]);
  EXPECT_EQ(r.y[static_cast<size_t>(size[2])], d.y[0]);
  EXPECT_EQ(r.y[static_cast<size_t>(size[2] + size[0])], d.y[static_cast<size_t>(first2)]);
  for (const IdentData::Run& run : r.runs) {
    for (int k = run.begin; k < run.end; ++k) EXPECT_EQ(r.validation[static_cast<size_t>(k)] != 0, run.validation);
  }
}

std::string EnsembleBytes(const std::string& index) {
  std::string all = ReadFileToString(index);
  for (int k = 0; k < 3; ++k) {
    char name[48];
    std::snprintf(name, sizeof name, ".model_%03d.json", k);
    all += ReadFileToString(index.substr(0, index.size() - 5) + name);
  }
  return all;
}

TEST(IdentBootstrap, SameBytesForOneAndTwoThreads) {
  const IdentData d = RobotData(10);
  IdentifyOptions o;
  o.type = FlsType::kT2;
  o.mfs = {2};
  o.max_iterations = 8;
  BootstrapOptions b;
  b.num_models = 3;
  b.seed = 11;
  const std::string dir = ::testing::TempDir() + "ident_bootstrap_";
  WriteBootstrapEnsemble(dir + "one.json", BootstrapEnsemble(d, o, b));
  b.num_threads = 2;
  const BootstrapResult two = BootstrapEnsemble(d, o, b);
  WriteBootstrapEnsemble(dir + "two.json", two);
  std::string one_bytes = EnsembleBytes(dir + "one.json"), two_bytes = EnsembleBytes(dir + "two.json");
  // The index names its files after its own stem.
  for (size_t p; (p = one_bytes.find("one.model")) != std::string::npos;) one_bytes.replace(p, 3, "two");
  EXPECT_EQ(one_bytes, two_bytes);
  // The resamples differ from one another.
  EXPECT_NE(two.drawn_blocks[0], two.drawn_blocks[1]);
  EXPECT_NE(two.models[0].upper_rules, two.models[1].upper_rules);
}

TEST(IdentBootstrap, CountZeroIsOneLineAndExitTwo) {
  const std::string dir = ::testing::TempDir() + "ident_bootstrap_cli/";
  const std::string index = dir + "index.json", out = dir + "stdout.txt";
  std::system(("mkdir -p " + dir).c_str());
  const int raw = std::system((std::string(T3TUNE_BINARY) + " identify --data " + T3TUNE_SOURCE_DIR +
                               "/datasets/case_study_var0.csv --out " + index + " --bootstrap 0 >" + out + " 2>&1")
                                  .c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  EXPECT_EQ(ReadFileToString(out), "t3tune: error: --bootstrap: bootstrap count = 0; must be >= 1\n");
  EXPECT_FALSE(std::ifstream(index).good());
}

}  // namespace
}  // namespace t3tune
