// The cancel flags of core/cancel.hpp: a simulation stops within one control period of the flag being set,
// an identification (one fit, the selection's folds, the bootstrap's models) throws Cancelled - not
// InputError - when it is set, and a flag that stays clear changes nothing (the same bits as no flag); Ctrl-C
// ends `t3tune identify` with one line, exit status 130 and nothing written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "t3tune/control/controller_interface.hpp"
#include "t3tune/ident/bootstrap_ensemble.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/ident/model_selection.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/sim/rollout.hpp"
#include "tune_cli_support.hpp"

namespace t3tune {
namespace {

// The project's controller, setting *flag at its `at`-th step (as a Ctrl-C arriving then would).
class CancellingController : public Controller {
 public:
  CancellingController(const ControllerConfig& config, std::atomic<bool>* flag, int at)
      : inner_(config), flag_(flag), at_(at) {}
  void Reset() override { inner_.Reset(); }
  ControllerOutput Step(const ControllerInput& in) override {
    if (++steps_ == at_) flag_->store(true);
    return inner_.Step(in);
  }
  std::unique_ptr<Controller> Clone() const override { return nullptr; }
  int steps() const { return steps_; }

 private:
  FuzzySmcController inner_;
  std::atomic<bool>* flag_;
  int at_, steps_ = 0;
};

TEST(Cancel, SimulationStopsWithinOneControlPeriodOfTheFlag) {
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  Scenario scenario;  // the case study: 10 000 control periods
  std::atomic<bool> flag{false};
  CancellingController c(config, &flag, 200);
  LoopWorkspace ws;
  ws.cancel = &flag;
  try {
    Simulate(&c, scenario, &ws);
    FAIL() << "not cancelled";
  } catch (const Cancelled& e) {
    EXPECT_STREQ(e.what(), "simulate: cancelled");
  }
  EXPECT_EQ(c.steps(), 200);  // the flag set in step 200 is seen before step 201
}

TEST(Cancel, ClearFlagGivesTheSimulationOfNoFlag) {
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  Scenario scenario;
  scenario.t_final = 2.0;
  scenario.process_noise_variance = 0.05;
  std::atomic<bool> flag{false};
  RolloutWorkspace plain(config), flagged(config);
  flagged.cancel = &flag;
  Trajectory a, b;
  Simulate(config, scenario, &plain, &a);
  Simulate(config, scenario, &flagged, &b);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_EQ(a.rows.size(), 2001u);
  EXPECT_EQ(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(TrajectoryRow)), 0);
}

IdentData RobotData() {
  DatasetOptions g;
  g.num_experiments = 8;
  g.seed = 4;
  const IdentLog log = ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot("smooth"))), "cancel log");
  return PrepareIdentData(log, {"z1", "z2", "z3"}, SmoothingDifferentiatorOptions(), IdentSplitOptions());
}

IdentifyOptions SmallFit() {
  IdentifyOptions o;
  o.type = FlsType::kT2;
  o.mfs = {2};
  o.max_iterations = 8;
  return o;
}

TEST(Cancel, ClearFlagGivesTheFitOfNoFlag) {
  const IdentData d = RobotData();
  IdentifyOptions o = SmallFit();
  IdentifySummary s;
  const std::string plain = ModelToJson(FitIdentData(d, o, &s)).dump();
  std::atomic<bool> flag{false};
  o.cancel = &flag;
  EXPECT_EQ(ModelToJson(FitIdentData(d, o, &s)).dump(), plain);
  EXPECT_GT(s.solver.iterations.size(), 1u);  // Ceres iterated, with the callback polling the clear flag
}

TEST(Cancel, SetFlagStopsEveryIdentificationWithCancelled) {
  const IdentData d = RobotData();
  std::atomic<bool> flag{true};
  IdentifyOptions o = SmallFit();
  o.cancel = &flag;
  IdentifySummary s;
  EXPECT_THROW(FitIdentData(d, o, &s), Cancelled);
  SelectionOptions sel;
  sel.base = o;
  sel.types = {FlsType::kT1};
  sel.mfs = {2};
  sel.regularisations = {1e-8};
  sel.folds = 2;
  sel.num_threads = 2;
  EXPECT_THROW(SelectModel(d, sel), Cancelled);  // the folds' errors are not reported as bad input
  BootstrapOptions b;
  b.num_models = 2;
  b.num_threads = 2;
  EXPECT_THROW(BootstrapEnsemble(d, o, b), Cancelled);
}

// Whether the process has a handler for SIGINT (the SigCgt mask of /proc/PID/status).
bool CatchesSigint(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("SigCgt:", 0) == 0) return ((std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1) != 0;
  }
  return false;
}

TEST(Cancel, SigintEndsTheIdentifyCommandWithOneLineAndNothingWritten) {
  const std::string dir = test::FreshDir("t3tune_cancel_test", "identify");
  const std::string log = std::string(T3TUNE_TEST_DATA_DIR) + "/../../datasets/case_study_var0.1.csv";
  // Nested T3 by output error: minutes of fitting, so the signal lands inside it.
  const pid_t pid = test::Spawn({"identify", "--data", log, "--out", dir + "/model.json", "--type", "t3", "--method",
                                 "output", "--max-iterations", "1000", "--threads", "1"},
                                dir);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!CatchesSigint(pid) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(CatchesSigint(pid)) << ReadFileToString(dir + "/stderr.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the fit
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  const auto stop_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > stop_deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      FAIL() << "identify went on after SIGINT";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(ReadFileToString(dir + "/stderr.txt"), "t3tune: identify: cancelled by Ctrl-C (SIGINT); nothing written\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/model.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/model.json.report.json"));
}

}  // namespace
}  // namespace t3tune
