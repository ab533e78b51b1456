// `t3tune tune` end to end: the default spec improves on the default gains and the result re-simulates to the
// same cost; the thread count does not change a byte; Ctrl-C then --resume ends where an uninterrupted run
// ends; diverging candidates do not break a run; a malformed spec is one line and exit status 2.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/rollout.hpp"
#include "t3tune/tune/aggregate.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tuning_spec.hpp"
#include "tune_cli_support.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::string kSpecs = std::string(T3TUNE_TEST_DATA_DIR) + "/specs";
const std::string kPaperSpec = std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml";

std::string FreshDir(const std::string& name) { return test::FreshDir("t3tune_tune_cli_test", name); }
using test::RunProgram;
using test::Spawn;
using test::Wait;

std::string Read(const std::string& path) { return ReadFileToString(path); }

// The spec's aggregate at the gains of a tuned.json (or the config's gains when `tuned` is empty), computed
// from fresh rollouts in this process.
double Resimulate(const TuningSpec& spec, const std::string& tuned) {
  std::vector<double> costs;
  for (const SpecScenario& m : spec.scenarios) {
    SimConfig c = m.config;
    if (!tuned.empty()) ApplyGainsJson(ReadJsonFile(tuned), tuned, &c.controller.gains);
    RolloutWorkspace ws(c.controller);
    const RolloutResult r = Simulate(c.controller, c.scenario, &ws);
    costs.push_back(PenalizedScenarioCost(RolloutProblem::Outcome(r, c.scenario, spec.weights),
                                          spec.options.divergence_penalty));
  }
  return AggregateCosts(costs, spec.options.aggregate, spec.options.quantile);
}

TEST(TuneCli, DefaultSpecImprovesByAThirdAndTheResultResimulatesExactly) {
  const std::string dir = FreshDir("paper");
  // No --spec: tuning/paper.yaml. A small budget: a fraction of the spec's own.
  ASSERT_EQ(RunProgram({"tune", "--out", dir, "--threads", "2", "--max-evaluations", "150", "--quiet"}, dir), 0)
      << Read(dir + "/stderr.txt");
  const nlohmann::json summary = ReadJsonFile(dir + "/summary.json");
  const double initial = summary.at("initial_cost").get<double>();
  const double best = summary.at("best_cost").get<double>();
  const std::string used = summary.at("spec_path").get<std::string>();  // relative when run from the source tree
  EXPECT_EQ(fs::canonical(used), fs::canonical(kPaperSpec)) << used;
  EXPECT_EQ(summary.at("scenarios").size(), 8u);
  EXPECT_EQ(summary.at("evaluations"), 151);
  EXPECT_LE(best, 0.7 * initial) << "initial " << initial << ", best " << best;

  // Fresh rollouts at the written gains give best_cost to the last bit, and the config's gains initial_cost.
  const TuningSpec spec = ReadTuningSpec(kPaperSpec);
  EXPECT_EQ(Resimulate(spec, dir + "/tuned.json"), best);
  EXPECT_EQ(Resimulate(spec, ""), initial);

  // `simulate --params` reads tuned.json; member s0 is the plain case study.
  ASSERT_EQ(spec.scenarios[0].name, "s0");
  ASSERT_EQ(ScenarioToJson(spec.scenarios[0].config.scenario), ScenarioToJson(Scenario()));
  const std::string sim = FreshDir("paper_simulate");
  ASSERT_EQ(RunProgram({"simulate", "--params", dir + "/tuned.json", "--out", sim}, sim), 0) << Read(sim + "/stderr.txt");
  const nlohmann::json s0 = ReadJsonFile(sim + "/summary.json");
  const nlohmann::json& after = summary.at("scenarios")[0].at("after");
  EXPECT_EQ(s0.at("tracking_rmse").get<double>(), after.at("tracking_rmse").get<double>());
  EXPECT_EQ(s0.at("energy").get<double>(), after.at("energy").get<double>());
}

TEST(TuneCli, OneAndTwoThreadsWriteIdenticalBytes) {
  const std::string one = FreshDir("threads1"), two = FreshDir("threads2");
  const std::string spec = kSpecs + "/short.yaml";
  ASSERT_EQ(RunProgram({"tune", "--spec", spec, "--out", one, "--threads", "1", "--quiet"}, one), 0) << Read(one + "/stderr.txt");
  // Without --quiet: the progress line is for terminals only, so a redirected stderr stays empty.
  ASSERT_EQ(RunProgram({"tune", "--spec", spec, "--out", two, "--threads", "2"}, two), 0) << Read(two + "/stderr.txt");
  EXPECT_EQ(Read(two + "/stderr.txt"), "");
  EXPECT_EQ(Read(one + "/tuned.json"), Read(two + "/tuned.json"));
  EXPECT_EQ(Read(one + "/history.csv"), Read(two + "/history.csv"));
  EXPECT_EQ(Read(one + "/summary.json"), Read(two + "/summary.json"));
  EXPECT_EQ(ReadJsonFile(one + "/session.json").at("threads_per_process"), 1);
  EXPECT_EQ(ReadJsonFile(two + "/session.json").at("threads_per_process"), 2);
  EXPECT_EQ(ReadJsonFile(two + "/summary.json").at("evaluations"), 41);  // the spec's 40 plus the initial point
}

TEST(TuneCli, SigintThenResumeEndsWhereAnUninterruptedRunEnds) {
  const std::string spec = kSpecs + "/short.yaml";
  const std::vector<std::string> common = {"tune", "--spec", spec, "--max-evaluations", "160", "--quiet"};
  const std::string ref = FreshDir("resume_reference"), cut = FreshDir("resume_interrupted");
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--out", ref, "--threads", "2"});
  ASSERT_EQ(RunProgram(args, ref), 0) << Read(ref + "/stderr.txt");

  args = common;
  args.insert(args.end(), {"--out", cut, "--threads", "1", "--checkpoint-interval", "0"});
  // SIGINT once the first checkpoint is written (while the run writes into CUT.partial). A run that finished
  // all its work before the signal arrived did not test anything: it is run again (a finished run's summary
  // says "termination": "budget", an interrupted one's "interrupted").
  bool interrupted = false;
  for (int attempt = 0; attempt < 3 && !interrupted; ++attempt) {
    fs::remove_all(cut + "/summary.json");
    const pid_t pid = Spawn(args, cut);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(cut + ".partial/checkpoint.jsonl") && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ::kill(pid, SIGINT);
    const int status = Wait(pid);
    interrupted = status == 130 && fs::exists(cut + "/summary.json") &&
                  ReadJsonFile(cut + "/summary.json").at("termination") == "interrupted";
    if (!interrupted) {
      ASSERT_TRUE(status == 0 || status == 130) << status << ": " << Read(cut + "/stderr.txt");
    }
  }
  ASSERT_TRUE(interrupted) << "three runs ended before the signal; " << Read(cut + "/stderr.txt");
  const nlohmann::json partial = ReadJsonFile(cut + "/summary.json");
  EXPECT_EQ(partial.at("termination"), "interrupted");
  const int done = partial.at("evaluations").get<int>();
  const int total = ReadJsonFile(ref + "/summary.json").at("evaluations").get<int>();
  EXPECT_LT(done, total);
  EXPECT_NE(Read(cut + "/stderr.txt").find("--resume"), std::string::npos);

  args = common;
  args.insert(args.end(), {"--out", cut, "--threads", "2", "--resume"});
  ASSERT_EQ(RunProgram(args, cut), 0) << Read(cut + "/stderr.txt");
  EXPECT_EQ(Read(cut + "/tuned.json"), Read(ref + "/tuned.json"));
  EXPECT_EQ(Read(cut + "/history.csv"), Read(ref + "/history.csv"));
  EXPECT_EQ(Read(cut + "/summary.json"), Read(ref + "/summary.json"));
  const nlohmann::json resumed = ReadJsonFile(cut + "/session.json");
  EXPECT_EQ(resumed.at("replayed_evaluations"), done);
  EXPECT_EQ(resumed.at("rollouts"), 4 * (total - done));
}

TEST(TuneCli, DivergingCandidatesStillGiveAFiniteBest) {
  const std::string dir = FreshDir("diverging");
  ASSERT_EQ(RunProgram({"tune", "--spec", kSpecs + "/diverging.yaml", "--out", dir, "--threads", "2", "--quiet"}, dir), 0)
      << Read(dir + "/stderr.txt");
  const CsvTable history = ReadCsv(dir + "/history.csv");
  const std::vector<double>& diverged = history.Column("num_diverged", "history.csv");
  const std::vector<double>& cost = history.Column("cost", "history.csv");
  int rows_with_divergence = 0;
  for (size_t k = 0; k < cost.size(); ++k) {
    ASSERT_TRUE(std::isfinite(cost[k])) << "row " << k;
    rows_with_divergence += diverged[k] > 0;
  }
  EXPECT_GT(rows_with_divergence, 0) << "no candidate diverged: the spec does not test what it should";
  const nlohmann::json summary = ReadJsonFile(dir + "/summary.json");
  const double penalty = summary.at("spec").at("objective").at("penalties").at("diverged").get<double>();
  const double best = summary.at("best_cost").get<double>();
  EXPECT_TRUE(std::isfinite(best));
  EXPECT_LT(best, penalty);  // a finite, non-diverged best
  for (const auto& s : summary.at("scenarios")) EXPECT_FALSE(s.at("after").at("diverged").get<bool>());
}

TEST(TuneCli, MalformedSpecIsOneLineAndExitStatusTwo) {
  const std::string dir = FreshDir("bad_spec");
  const std::string spec = kSpecs + "/bad_algorithm.yaml";
  EXPECT_EQ(RunProgram({"tune", "--spec", spec, "--out", dir + "/out"}, dir), 2);
  const std::string err = Read(dir + "/stderr.txt");
  EXPECT_EQ(err, "t3tune: error: " + spec + ":5: algorithm: unknown algorithm 'LBFGS' (expected one of BOBYQA, SBPLX, "
                 "COBYLA, NELDERMEAD, CRS2, ISRES, DIRECT, ESCH)\n");
  EXPECT_FALSE(fs::exists(dir + "/out"));  // nothing written
  EXPECT_EQ(RunProgram({"tune", "--spec", kSpecs + "/short.yaml", "--out", dir + "/out", "--algorithm", "nope"}, dir), 2);
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
}  // namespace t3tune
