// Model selection by cross-validation on time blocks (model_selection.hpp).
// - The fold RMSEs against an independent recomputation (folds built by hand, evaluator on the held-out
//   blocks), and the fold assignment's balance.
// - The choice rules on a hand-made table; repeated cross-validation's folds.
// - Generalisation (workflows/selection_study.hpp): every candidate refitted on the whole log and scored
//   against F_true on two fresh logs of the same generator (other seeds): the chosen candidate's RMSE
//   within 10 % of the best candidate's, on the 3 committed case-study logs (all) and on 3 synthetic robots
//   x 5 seeds (at least 14 of 15); the nesting contract on every refit. (The chosen one has the lowest
//   cross-validation RMSE by construction; this asks whether that choice holds on data it never saw.)
// - Determinism: the candidate table (without its seconds column) and the model are the same bytes with 1
//   and 2 threads and with either order of starting the fits.
// - Bad input, through the program: a log with fewer blocks than folds, a fold with no excitation: one
//   line naming the log, exit 2, no file written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/model_selection.hpp"
#include "t3tune/io/model_file.hpp"
#include "documented_build.hpp"
#include "workflows/selection_study.hpp"

namespace t3tune {
namespace {

IdentLog RobotLog(const char* robot, std::uint64_t seed, int experiments) {
  DatasetOptions g;
  g.num_experiments = experiments;
  g.process_noise_variance = 0.01;
  g.seed = seed;
  return ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot(robot))),
                       std::string(robot) + " seed " + std::to_string(seed));
}


constexpr int kStudyExperiments = 120;  // 0.5 s each: about 6 000 samples per log

SelectionOptions SmallGrid() {
  SelectionOptions o;
  o.types = {FlsType::kT1, FlsType::kT2, FlsType::kT3};
  o.mfs = {2, 3};
  o.regularisations = {1e-8, 1e-2};
  o.folds = 4;
  o.base.max_iterations = 10;
  return o;
}

// The cross-validation numbers recomputed here from the fold assignment: each fold's training set built
// by hand, the richest type fitted by FitIdentData and scored by the evaluator on the held-out blocks.
TEST(IdentSelection, FoldRmsesMatchAnIndependentRecomputation) {
  SelectionOptions o = SmallGrid();
  o.types = {FlsType::kT1, FlsType::kT3};
  o.mfs = {2};
  const IdentLog log = RobotLog("saturation", 2, 12);
  const IdentData d = PrepareIdentData(log, o.base.inputs, o.base.differentiator, o.base.split);
  const SelectionResult r = SelectModel(d, o);
  // Blocks of 0.5 s: each in one fold, folds differing by at most one block in size.
  std::vector<int> blocks_per_fold(static_cast<size_t>(o.folds), 0);
  for (int f : r.fold_of_block) ++blocks_per_fold[static_cast<size_t>(f)];
  const auto [lo, hi] = std::minmax_element(blocks_per_fold.begin(), blocks_per_fold.end());
  EXPECT_GE(*lo, 1);
  EXPECT_LE(*hi - *lo, 1);
  for (const CandidateResult& c : r.candidates) {
    if (c.candidate.type != FlsType::kT3) continue;
    ASSERT_EQ(c.fold_rmse.size(), static_cast<size_t>(o.folds));
    for (int f = 0; f < o.folds; ++f) {
      IdentData fold = d;
      std::vector<long> seen;
      for (int k = 0; k < d.NumSamples(); ++k) {
        const long b = static_cast<long>(std::floor((d.t[static_cast<size_t>(k)] - d.t.front()) / 0.5));
        if (seen.empty() || seen.back() != b) seen.push_back(b);
        fold.validation[static_cast<size_t>(k)] = r.fold_of_block[seen.size() - 1] == f;
      }
      for (IdentData::Run& run : fold.runs) run.validation = fold.validation[static_cast<size_t>(run.begin)] != 0;
      IdentifyOptions fit = CandidateOptions(o.base, c.candidate);
      fit.keep_start_on_validation = false;
      IdentifySummary s;
      FlsEvaluator eval(FitIdentData(fold, fit, &s));
      double sum = 0.0;
      int count = 0;
      for (int k = 0; k < d.NumSamples(); ++k) {
        if (!fold.validation[static_cast<size_t>(k)]) continue;
        const double e = eval.Evaluate(&d.x[static_cast<size_t>(k * d.NumInputs())]) - d.y[static_cast<size_t>(k)];
        sum += e * e;
        ++count;
      }
      EXPECT_NEAR(c.fold_rmse[static_cast<size_t>(f)], std::sqrt(sum / count), 1e-12) << c.candidate.Name() << " fold " << f;
    }
  }
  // The choice is the lowest mean.
  for (const CandidateResult& c : r.candidates) EXPECT_GE(c.mean_rmse, r.candidates[static_cast<size_t>(r.chosen)].mean_rmse);
}

constexpr int kFreshExperiments = 200;  // of each yardstick log: ~10 000 samples

// What the two tests below assert of a study row: the chosen refit is the selection's model, and the nesting
// contract on every refit (training RMSE T3 <= T2 <= T1 along the stages, the embedding keeping the
// output to the last bits of the type reduction, IdentNesting: 1e-12; no stage worse than its start on
// the validation blocks).
void ExpectStudyRowHolds(const SelectionStudyRow& r, int candidates) {
  EXPECT_EQ(r.refits, candidates) << r.Format();
  EXPECT_TRUE(r.chosen_is_final_fit) << r.Format();
  EXPECT_LE(r.worst_stage_train_increase, 1e-12) << r.Format();
  EXPECT_EQ(r.stages_worse_than_start, 0) << r.Format();
}

// The committed case-study logs (inputs z1, z2, z3, t): every candidate refitted on the whole log and
// scored on two fresh logs of the same plant and noise (the generator's case study, seeds 2 and 3; the
// committed logs are seed 1, datasets/README.md). 40 experiments like the committed logs, not more: t is a
// model input, and a longer fresh log would score every candidate on times the log never reached.
TEST(IdentSelection, CaseStudyLogsChoiceWithinTenPercentOfTheBestOnFreshLogs) {
  SelectionOptions o = SmallGrid();
  o.base.inputs = {"z1", "z2", "z3", "t"};
  for (const double variance : {0.0, 0.05, 0.1}) {
    const std::string name = variance == 0.0 ? "0" : variance == 0.05 ? "0.05" : "0.1";
    const IdentLog log = ReadIdentLog(std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var" + name + ".csv");
    std::vector<IdentData> fresh;
    for (std::uint64_t seed : {2, 3}) {
      DatasetOptions g;
      g.process_noise_variance = variance;
      g.seed = seed;
      fresh.push_back(PrepareIdentData(ParseIdentLog(FormatCsv(GenerateDataset(g)), "case study seed " + std::to_string(seed)),
                                       o.base.inputs, o.base.differentiator, o.base.split));
    }
    const SelectionStudyRow r =
        ScoreSelection(PrepareIdentData(log, o.base.inputs, o.base.differentiator, o.base.split), fresh[0], fresh[1], o);
    std::printf("%s\n", r.Format().c_str());
    ExpectStudyRowHolds(r, 12);
    EXPECT_LE(r.Ratio(), 1.10) << r.Format();
    EXPECT_LE(r.SecondRatio(), 1.10) << r.Format();
  }
}

// Robots of other shapes than the case study (workflows/selection_study.hpp): 3 synthetic robots (smooth,
// with a saturation, with a product term) x 5 data seeds, 120 experiments (~6 000 samples) each, every
// candidate of the small grid refitted on the whole log and scored against F_true on two fresh logs of 200
// experiments. Asserted: on every log, the choice's RMSE against the logged target y on each fresh log (its
// validation RMSE on data selection never saw) within 10 % of the best candidate's; against F_true, within 10 %
// in at least 14 of the 15 logs on each fresh log (the one miss, smooth seed 3, with its numbers:
// docs/identification.md). A reduced
// workload (the sanitizer build, tests/documented_build.hpp) runs seed 1 of each robot only, with the nesting
// contract and the ratios against y asserted and the F_true ratios printed.
TEST(IdentSelection, ChoiceWithinTenPercentOfTheBestOnThreeSyntheticRobotsOverFiveSeeds) {
  SelectionStudyOptions o;
  o.num_experiments = kStudyExperiments;
  o.fresh_experiments = kFreshExperiments;
  o.selection = SmallGrid();
  o.selection.folds = 5;
  o.selection.num_threads = 2;
  const bool instrumented = testing::ReducedWorkload();
  if (instrumented) o.seeds = {1};
  int rows = 0, within = 0, second_within = 0;
  double worst = 0.0;
  for (const std::string& robot : o.robots) {
    for (std::uint64_t seed : o.seeds) {
      const SelectionStudyRow r = RunSelectionStudyOne(robot, seed, o);
      std::printf("%s\n", r.Format().c_str());
      ExpectStudyRowHolds(r, 12);  // 3 types x 2 MF counts x 2 regularisations
      EXPECT_LE(r.TargetRatio(), 1.10) << r.Format();
      EXPECT_LE(r.SecondTargetRatio(), 1.10) << r.Format();
      within += r.Ratio() <= 1.10 ? 1 : 0;
      second_within += r.SecondRatio() <= 1.10 ? 1 : 0;
      worst = std::max(worst, r.Ratio());
      ++rows;
    }
  }
  std::printf("chosen within 10 %% of the best candidate on F_true: %d of %d (second fresh log %d), worst ratio %.3f\n",
              within, rows, second_within, worst);
  if (instrumented) return;
  EXPECT_EQ(rows, 15);
  EXPECT_GE(within, 14);
  EXPECT_GE(second_within, 14);
}

std::string WithoutLastColumn(const std::string& csv) {
  std::string out;
  size_t begin = 0;
  while (begin < csv.size()) {
    const size_t end = csv.find('\n', begin);
    const std::string row = csv.substr(begin, end - begin);
    out += row.substr(0, row.rfind(',')) + "\n";
    begin = end + 1;
  }
  return out;
}

TEST(IdentSelection, SameBytesForOneAndTwoThreads) {
  SelectionOptions o = SmallGrid();
  o.mfs = {2, 3};
  o.types = {FlsType::kT1, FlsType::kT3};
  o.folds = 3;
  o.seed = 9;
  const IdentLog log = RobotLog("product", 3, 10);
  const IdentData d = PrepareIdentData(log, o.base.inputs, o.base.differentiator, o.base.split);
  const SelectionResult one = SelectModel(d, o);
  o.num_threads = 2;
  const SelectionResult two = SelectModel(d, o);
  EXPECT_EQ(WithoutLastColumn(one.TableCsv()), WithoutLastColumn(two.TableCsv()));
  EXPECT_EQ(ModelToJson(one.model).dump(), ModelToJson(two.model).dump());
  EXPECT_EQ(one.fold_of_block, two.fold_of_block);
  // The order the fits are started in (largest group first, or the table's) changes no byte either.
  o.largest_first = false;
  const SelectionResult table_order = SelectModel(d, o);
  EXPECT_EQ(WithoutLastColumn(one.TableCsv()), WithoutLastColumn(table_order.TableCsv()));
  EXPECT_EQ(ModelToJson(one.model).dump(), ModelToJson(table_order.model).dump());
  // Another seed deals the blocks differently.
  o.seed = 10;
  const SelectionResult other = SelectModel(d, o);
  EXPECT_NE(one.fold_of_block, other.fold_of_block);
}

// Repeated cross-validation: repeat 0 is the plain k-fold run (same seed), repeat 1 the deal of seed + 1.
TEST(IdentSelection, RepeatsAppendTheFoldsOfTheNextSeed) {
  SelectionOptions o = SmallGrid();
  o.types = {FlsType::kT1};
  o.mfs = {2};
  o.regularisations = {1e-2};
  o.folds = 3;
  const IdentData d = PrepareIdentData(RobotLog("product", 4, 10), o.base.inputs, o.base.differentiator, o.base.split);
  const SelectionResult once = SelectModel(d, o);
  o.repeats = 2;
  const SelectionResult twice = SelectModel(d, o);
  o.repeats = 1;
  o.seed = 2;
  const SelectionResult next = SelectModel(d, o);
  ASSERT_EQ(twice.candidates[0].fold_rmse.size(), 6u);
  EXPECT_EQ(twice.fits, 2 * once.fits);
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(twice.candidates[0].fold_rmse[static_cast<size_t>(f)], once.candidates[0].fold_rmse[static_cast<size_t>(f)]);
    EXPECT_EQ(twice.candidates[0].fold_rmse[static_cast<size_t>(3 + f)], next.candidates[0].fold_rmse[static_cast<size_t>(f)]);
  }
  EXPECT_EQ(twice.fold_of_block, once.fold_of_block);
}

// The two choice rules on a hand-made table (means, standard deviations over 4 folds: standard error
// std / 2). Lowest mean: c (0.100). One standard error: the bound is 0.100 + 0.02 / 2 = 0.110; a (0.108,
// 10 parameters) is the simplest within it; b (0.105) has more parameters, d (0.111, 5 parameters) is out.
TEST(IdentSelection, ChoiceRulesOnAHandMadeTable) {
  auto row = [](double mean, double std, int parameters) {
    CandidateResult c;
    c.evaluated = true;
    c.mean_rmse = mean;
    c.std_rmse = std;
    c.num_parameters = parameters;
    return c;
  };
  const std::vector<CandidateResult> table = {row(0.108, 0.01, 10), row(0.105, 0.01, 20), row(0.100, 0.02, 40),
                                              row(0.111, 0.01, 5)};
  EXPECT_EQ(ChooseCandidate(table, SelectionRule::kLowestMean, 4), 2);
  EXPECT_EQ(ChooseCandidate(table, SelectionRule::kOneStandardError, 4), 0);
  std::vector<CandidateResult> skipped = table;
  skipped[2].evaluated = false;  // the best is now b (0.105 + 0.01 / 2 = 0.110): a again, d still out
  EXPECT_EQ(ChooseCandidate(skipped, SelectionRule::kLowestMean, 4), 1);
  EXPECT_EQ(ChooseCandidate(skipped, SelectionRule::kOneStandardError, 4), 0);
}

TEST(IdentSelection, BudgetSkipsWholeGroupsInParameterOrder) {
  SelectionOptions o = SmallGrid();
  o.types = {FlsType::kT1};
  o.mfs = {3, 2};
  o.regularisations = {1e-2};
  o.folds = 3;
  o.max_fits = 3;  // one group: 3 folds x 1 stage
  const IdentData d = PrepareIdentData(RobotLog("smooth", 1, 10), o.base.inputs, o.base.differentiator, o.base.split);
  const SelectionResult r = SelectModel(d, o);
  ASSERT_EQ(r.candidates.size(), 2u);
  EXPECT_EQ(r.fits, 3);
  EXPECT_FALSE(r.candidates[0].evaluated);  // 3 MFs: more parameters, over the budget
  EXPECT_TRUE(r.candidates[1].evaluated);
  EXPECT_EQ(r.chosen, 1);
  EXPECT_EQ(r.candidates[1].fold_rmse.size(), 3u);
}

int RunTool(const std::string& args, const std::string& out_path) {
  const int raw = std::system((std::string(T3TUNE_BINARY) + " " + args + " >" + out_path + " 2>&1").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// 40 rows over 1 s: two blocks of 0.5 s; z1 stops moving in the second.
std::string TwoBlockLog() {
  std::string s = "t,z1,z2,z3,u1,u2\n";
  for (int k = 0; k < 40; ++k) {
    const double t = 0.025 * k;
    const double z1 = t < 0.5 ? std::sin(10.0 * t) : 0.25;
    char row[160];
    std::snprintf(row, sizeof row, "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", t, z1, std::cos(7.0 * t), std::sin(3.0 * t) + t * t,
                  std::cos(5.0 * t), std::sin(2.0 * t));
    s += row;
  }
  return s;
}

TEST(IdentSelection, BadFoldsAreOneLineAndExitTwo) {
  const std::string dir = ::testing::TempDir() + "ident_selection/";
  const std::string log = dir + "two_blocks.csv", model = dir + "m.json", out = dir + "stdout.txt";
  WriteFileAtomic(log, TwoBlockLog());
  std::remove(model.c_str());
  const std::string base = "identify --data " + log + " --out " + model + " --select --select-mfs 2 --block 0.5";
  EXPECT_EQ(RunTool(base + " --folds 5", out), 2);
  std::string printed = ReadFileToString(out);
  EXPECT_EQ(printed, "t3tune: error: " + log + ": the log has 2 blocks of 0.5 s with samples; 5 folds need at least as many "
                     "(use fewer folds or shorter blocks)\n");
  EXPECT_EQ(RunTool(base + " --folds 2 --seed 1", out), 2);
  printed = ReadFileToString(out);
  EXPECT_NE(printed.find(log + ": selection fold "), std::string::npos) << printed;
  EXPECT_NE(printed.find("has no excitation: model input 'z1' is constant over it (0.25)"), std::string::npos) << printed;
  EXPECT_EQ(std::count(printed.begin(), printed.end(), '\n'), 1) << printed;
  EXPECT_FALSE(std::ifstream(model).good());
}

TEST(IdentSelection, CommandWritesModelTablePlotAndReport) {
  const std::string dir = ::testing::TempDir() + "ident_selection_cli/";
  const std::string log = dir + "log.csv", model = dir + "m.json", out = dir + "stdout.txt";
  DatasetOptions g;
  g.num_experiments = 10;
  g.seed = 6;
  WriteFileAtomic(log, FormatCsv(GenerateDataset(g, SyntheticRobot("smooth"))));
  ASSERT_EQ(RunTool("identify --data " + log + " --out " + model +
                        " --select --select-types t1,t2 --select-mfs 2,3 --select-regularisations 1e-8,1e-2 --folds 3"
                        " --max-iterations 5 --threads 2",
                    out),
            0)
      << ReadFileToString(out);
  const FlsModel m = ReadModelFile(model);
  const std::string table = ReadFileToString(model + ".candidates.csv");
  EXPECT_EQ(table.substr(0, table.find('\n')),
            "type,mfs,regularisation,method,parameters,evaluated,mean_rmse,std_rmse,fold_1,fold_2,fold_3,chosen,seconds");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 1 + 2 * 2 * 2);
  EXPECT_EQ(std::count(table.begin(), table.end(), ','), 12 * 9);  // 13 columns in every row
  const std::string printed = ReadFileToString(out);
  EXPECT_NE(printed.find("chosen: "), std::string::npos) << printed;
  EXPECT_TRUE(std::ifstream(model + ".report.json").good());
  if (printed.find("gnuplot not found") == std::string::npos) {
    EXPECT_TRUE(std::ifstream(model + ".candidates.png").good());
  }
  EXPECT_TRUE(m.type == FlsType::kT1 || m.type == FlsType::kT2);
}

}  // namespace
}  // namespace t3tune
