// The evaluator backend's selection (include/t3tune/fuzzy/evaluator_backend.hpp): names, refusals, the
// environment variable through the program, and what each backend the CPU runs gives against the portable one.
//
// ctest also runs the evaluator and closed-loop tests once per backend with T3TUNE_EVALUATOR_BACKEND set
// (tests/CMakeLists.txt). A backend this CPU cannot run is a skip, decided here before any test starts: the
// binary prints why and exits 77 (ctest's SKIP_RETURN_CODE).
#include <gtest/gtest.h>

#include <array>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/fuzzy/evaluator_backend.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {
namespace {

const bool kBackendRunsHere = [] {
  const char* name = std::getenv(kEvaluatorBackendVariable);
  std::string why;
  const std::vector<std::string> known = EvaluatorBackendNames();
  // Only a known backend is skipped: a misspelt one fails the tests (the first evaluation throws).
  if (name != nullptr && std::find(known.begin(), known.end(), name) != known.end() &&
      !EvaluatorBackendSupported(name, &why)) {
    std::printf("skipped: %s\n", why.c_str());
    std::fflush(stdout);
    std::_Exit(77);
  }
  return true;
}();

// Restores the backend active when the test started.
struct BackendGuard {
  std::string saved = ActiveEvaluatorBackend();
  ~BackendGuard() { SetEvaluatorBackend(saved); }
};

std::vector<std::string> SupportedBackends() {
  std::vector<std::string> out;
  for (const std::string& b : EvaluatorBackendNames()) {
    if (EvaluatorBackendSupported(b)) out.push_back(b);
  }
  return out;
}

TEST(EvaluatorBackend, NamesChoicesAndOneLineRefusals) {
  BackendGuard guard;
  EXPECT_EQ(EvaluatorBackendNames(), (std::vector<std::string>{"portable", "avx2", "avx512"}));
  EXPECT_TRUE(EvaluatorBackendSupported("portable"));
  EXPECT_TRUE(EvaluatorBackendSupported("auto"));
  EXPECT_TRUE(EvaluatorBackendSupported(AutoEvaluatorBackend()));
  const std::string before = ActiveEvaluatorBackend();
  try {
    SetEvaluatorBackend("sse9", "--backend");
    ADD_FAILURE() << "accepted sse9";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--backend: unknown evaluator backend 'sse9' (expected auto, portable, avx2, avx512)");
  }
  EXPECT_EQ(ActiveEvaluatorBackend(), before);  // a refused name changes nothing
  for (const std::string& b : EvaluatorBackendNames()) {
    std::string why;
    if (EvaluatorBackendSupported(b, &why)) {
      SetEvaluatorBackend(b);
      EXPECT_EQ(ActiveEvaluatorBackend(), b);
      EXPECT_EQ(BatchPowSeriesIsDirect(), b == "avx512");
    } else {
      EXPECT_NE(why.find("which this CPU does not have"), std::string::npos) << why;
      EXPECT_THROW(SetEvaluatorBackend(b), InputError);
    }
  }
  SetEvaluatorBackend("auto");
  EXPECT_EQ(ActiveEvaluatorBackend(), AutoEvaluatorBackend());
}

// A T3 model (two inputs, 3 x 4 MFs, the default slices) at 2000 points: every backend stays within a few
// ulp of the portable one (the kernels' documented accuracy: log / exp within 2 ulp of glibc, direct powers
// within 8 ulp of pow), y and the regressor alike.
TEST(EvaluatorBackend, EveryBackendAgreesWithThePortableOneToAFewUlp) {
  BackendGuard guard;
  FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"a", "b"}, {{-1.0, 1.0}, {-2.0, 2.0}}, {3, 4});
  for (size_t r = 0; r < m.upper_rules.size(); ++r) {
    m.upper_rules[r] = std::sin(1.0 + static_cast<double>(r));
    m.lower_rules[r] = std::cos(2.0 + static_cast<double>(r));
  }
  std::vector<std::array<double, 2>> points;
  for (int k = 0; k < 2000; ++k) points.push_back({-1.2 + 2.4 * std::fmod(0.618 * k, 1.0), -2.2 + 4.4 * std::fmod(0.414 * k, 1.0)});
  auto evaluate = [&](const std::string& backend, std::vector<double>* regressors) {
    SetEvaluatorBackend(backend);
    FlsEvaluator e(m);
    FlsRegressor<double> reg(e.layout());
    std::vector<double> y;
    for (const auto& p : points) {
      y.push_back(e.Evaluate(p.data(), &reg));
      regressors->insert(regressors->end(), reg.upper.begin(), reg.upper.end());
    }
    return y;
  };
  std::vector<double> reg_portable;
  const std::vector<double> y_portable = evaluate("portable", &reg_portable);
  for (const std::string& b : SupportedBackends()) {
    std::vector<double> reg;
    const std::vector<double> y = evaluate(b, &reg);
    double worst = 0.0;
    int differing = 0;
    for (size_t k = 0; k < y.size(); ++k) {
      worst = std::max(worst, std::abs(y[k] - y_portable[k]));
      differing += y[k] != y_portable[k];
    }
    for (size_t k = 0; k < reg.size(); ++k) worst = std::max(worst, std::abs(reg[k] - reg_portable[k]));
    std::printf("%-8s: %4d of %zu outputs differ from portable's bits, largest difference %.3g\n", b.c_str(),
                differing, y.size(), worst);
    std::fflush(stdout);  // before a later test forks the program
    EXPECT_LE(worst, 1e-14) << b;
    if (b == "portable") {
      EXPECT_EQ(differing, 0);
    }
  }
}

// What a test's program run gives under one backend: the output directory's files.
struct BackendRun {
  std::string trajectory, history;
  nlohmann::json summary;
};

// `args` + "--out DIR" under T3TUNE_EVALUATOR_BACKEND=backend (this process's own value restored after).
BackendRun RunUnder(const std::string& backend, std::vector<std::string> args, const std::string& tag) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("backend_" + tag + "_" + backend + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "logs");
  args.insert(args.end(), {"--out", (dir / "out").string()});
  const char* before = std::getenv(kEvaluatorBackendVariable);
  const std::string saved = before != nullptr ? before : "";
  ::setenv(kEvaluatorBackendVariable, backend.c_str(), 1);
  const testing::ProgramRun r = testing::RunT3tune(args, (dir / "logs").string());
  if (before != nullptr) {
    ::setenv(kEvaluatorBackendVariable, saved.c_str(), 1);
  } else {
    ::unsetenv(kEvaluatorBackendVariable);
  }
  EXPECT_EQ(r.status, 0) << backend << ": " << r.err;
  BackendRun out;
  out.trajectory = testing::ReadWhole((dir / "out/trajectory.csv").string());
  out.history = testing::ReadWhole((dir / "out/history.csv").string());
  out.summary = nlohmann::json::parse(testing::ReadWhole((dir / "out/summary.json").string()));
  std::filesystem::remove_all(dir);
  return out;
}

double LargestDifference(const std::string& a_csv, const std::string& b_csv) {
  const CsvTable a = ParseCsv(a_csv, "a.csv"), b = ParseCsv(b_csv, "b.csv");
  EXPECT_EQ(a.names, b.names);
  double worst = 0.0;
  for (size_t c = 0; c < a.columns.size() && c < b.columns.size(); ++c) {
    EXPECT_EQ(a.columns[c].size(), b.columns[c].size());
    for (size_t r = 0; r < a.columns[c].size() && r < b.columns[c].size(); ++r) {
      worst = std::max(worst, std::abs(a.columns[c][r] - b.columns[c][r]));
    }
  }
  return worst;
}

// The program refuses a bad T3TUNE_EVALUATOR_BACKEND before any work: one line, exit 2, nothing written.
TEST(EvaluatorBackend, TheProgramRefusesABadEnvironmentValueFirst) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("backend_env_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "logs");
  const char* before = std::getenv(kEvaluatorBackendVariable);
  const std::string saved = before != nullptr ? before : "";
  ::setenv(kEvaluatorBackendVariable, "avx9", 1);
  const testing::ProgramRun r = testing::RunT3tune(
      {"simulate", "--config", std::string(T3TUNE_TEST_DATA_DIR) + "/configs/short.yaml", "--out", (dir / "out").string()},
      (dir / "logs").string());
  if (before != nullptr) {
    ::setenv(kEvaluatorBackendVariable, saved.c_str(), 1);
  } else {
    ::unsetenv(kEvaluatorBackendVariable);
  }
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "t3tune: error: T3TUNE_EVALUATOR_BACKEND: unknown evaluator backend 'avx9' (expected auto, portable, avx2, "
            "avx512)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

// The backends do not give the portable one's bits (docs/evaluator.md#backends), so this pins the
// documented difference instead: `simulate` of tests/data/configs/short.yaml (1 s) stays within 1e-10 of the
// portable trajectory in every column (measured: 2.0e-12 avx2, 5.9e-12 avx512), and a 6-evaluation `tune` of
// tests/data/specs/short.yaml ends at the portable run's best cost to 1e-14 relative (measured: equal). Each
// backend is reproducible: a second run gives the same bytes.
TEST(EvaluatorBackend, SimulateAndTuneAgainstThePortableBackend) {
  const std::string data = T3TUNE_TEST_DATA_DIR;
  const std::vector<std::string> simulate = {"simulate", "--config", data + "/configs/short.yaml"};
  const std::vector<std::string> tune = {"tune", "--spec", data + "/specs/short.yaml", "--max-evaluations", "6",
                                         "--quiet", "--threads", "2"};
  const BackendRun sim_portable = RunUnder("portable", simulate, "sim");
  const BackendRun tune_portable = RunUnder("portable", tune, "tune");
  ASSERT_FALSE(sim_portable.trajectory.empty());
  for (const std::string& b : SupportedBackends()) {
    const BackendRun sim = RunUnder(b, simulate, "sim");
    const double worst = LargestDifference(sim.trajectory, sim_portable.trajectory);
    std::printf("%-8s: simulate trajectory %s portable's bytes, largest difference %.3g\n", b.c_str(),
                sim.trajectory == sim_portable.trajectory ? "equals" : "differs from", worst);
    std::fflush(stdout);
    EXPECT_LE(worst, 1e-10) << b;
    EXPECT_NEAR(sim.summary.at("tracking_rmse").get<double>(), sim_portable.summary.at("tracking_rmse").get<double>(),
                1e-12) << b;
    EXPECT_EQ(RunUnder(b, simulate, "sim_again").trajectory, sim.trajectory) << b;
    const BackendRun t = RunUnder(b, tune, "tune");
    const double best = t.summary.at("best_cost").get<double>();
    const double best_portable = tune_portable.summary.at("best_cost").get<double>();
    std::printf("%-8s: tune history %s portable's bytes, best cost %.17g (portable %.17g)\n", b.c_str(),
                t.history == tune_portable.history ? "equals" : "differs from", best, best_portable);
    std::fflush(stdout);  // a forked child would write the buffer again
    EXPECT_NEAR(best, best_portable, 1e-14 * best_portable) << b;
    if (b == "portable") {
      EXPECT_EQ(sim.trajectory, sim_portable.trajectory);
      EXPECT_EQ(t.history, tune_portable.history);
    }
  }
}

}  // namespace
}  // namespace t3tune
