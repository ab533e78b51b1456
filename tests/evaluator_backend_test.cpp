// The evaluator backend's selection (include/t3tune/fuzzy/evaluator_backend.hpp): names, refusals, the
// environment variable through the program, and the contract: every backend the CPU runs gives the portable
// one's bits (random models of every kind, the batches, `simulate` and `tune` output bytes).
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
#include <cstring>
#include <random>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>


#include "cli_run.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/fuzzy/evaluator_backend.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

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
    } else {
      EXPECT_NE(why.find("which this CPU does not have"), std::string::npos) << why;
      EXPECT_THROW(SetEvaluatorBackend(b), InputError);
    }
  }
  SetEvaluatorBackend("auto");
  EXPECT_EQ(ActiveEvaluatorBackend(), AutoEvaluatorBackend());
}

// A seeded random model: type, 1-4 inputs, 2-9 MFs per input (fewer with more inputs), jittered centres and
// widths (wl <= wu), for T3 the default slices or 1-4 random ones (levels down to 0.05: exponents 1/a up to 20,
// so the log / exp route as well as the direct powers), any output reading, constant or first-order
// consequents.
FlsModel RandomModel(std::mt19937_64& rng) {
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const FlsType type = static_cast<FlsType>(rng() % 3);
  const int n = 1 + static_cast<int>(rng() % 4);
  std::vector<std::string> names;
  std::vector<std::array<double, 2>> ranges;
  std::vector<int> mfs;
  for (int i = 0; i < n; ++i) {
    names.push_back("x" + std::to_string(i));
    const double lo = uniform(-3.0, 0.0);
    ranges.push_back({lo, lo + uniform(0.5, 4.0)});
    mfs.push_back(2 + static_cast<int>(rng() % (n <= 2 ? 8 : n == 3 ? 4 : 3)));
  }
  FlsModel m = FlsModel::MakeGrid(type, names, ranges, mfs, uniform(1.0, 2.0), uniform(0.5, 1.0));
  for (FlsInput& in : m.inputs) {
    for (size_t j = 0; j < in.centres.size(); ++j) {
      in.centres[j] += uniform(-0.1, 0.1);
      in.upper_widths[j] *= uniform(0.8, 1.3);
      in.lower_widths[j] = type == FlsType::kT1 ? in.upper_widths[j] : in.upper_widths[j] * uniform(0.3, 1.0);
    }
  }
  if (type == FlsType::kT3) {
    if (rng() % 2 == 0) {
      m.slices.clear();
      const int k = 1 + static_cast<int>(rng() % 4);
      for (int s = 0; s < k; ++s) {
        const double al = uniform(0.05, 1.0);
        m.slices.push_back({al, rng() % 4 == 0 ? al : uniform(al, 1.0)});
      }
    }
    m.output_reading = static_cast<OutputReading>(rng() % 3);
  }
  if (rng() % 4 == 0) m = m.WithFirstOrderConsequents();
  for (double& w : m.upper_rules) w = uniform(-2.0, 2.0);
  for (double& w : m.lower_rules) w = uniform(-2.0, 2.0);
  if (type == FlsType::kT1) m.lower_rules = m.upper_rules;
  return m;
}

// y and both regressor halves of `models` random models at 40 points each (every 7th input exactly on a
// centre, some outside the centres' range), every value appended to one vector, under `backend`.
std::vector<double> EvaluateRandomModels(const std::string& backend, int models, std::string* kinds) {
  SetEvaluatorBackend(backend);
  std::mt19937_64 rng(20261218);
  std::vector<double> out;
  int t3 = 0, first_order = 0, four_inputs = 0, log_route = 0;
  for (int k = 0; k < models; ++k) {
    const FlsModel m = RandomModel(rng);
    std::string why;
    EXPECT_TRUE(m.IsValid(&why)) << why;
    FlsEvaluator e(m);
    FlsRegressor<double> reg(e.layout());
    t3 += m.type == FlsType::kT3;
    first_order += m.consequent_order == ConsequentOrder::kFirstOrder;
    four_inputs += m.NumInputs() == 4;
    log_route += !e.layout().upper_powers.SeriesUsable();
    for (int point = 0; point < 40; ++point) {
      std::array<double, 4> x{};
      for (int i = 0; i < m.NumInputs(); ++i) {
        const std::vector<double>& c = m.inputs[static_cast<size_t>(i)].centres;
        x[static_cast<size_t>(i)] =
            point % 7 == 0 ? c[rng() % c.size()]
                           : std::uniform_real_distribution<double>(c.front() - 0.6, c.back() + 0.6)(rng);
      }
      if (point % 2 == 0) {
        out.push_back(e.Evaluate(x.data(), &reg));
        out.insert(out.end(), reg.upper.begin(), reg.upper.end());
        out.insert(out.end(), reg.lower.begin(), reg.lower.end());
      } else {
        out.push_back(e.Evaluate(x.data()));
      }
    }
  }
  *kinds = std::to_string(t3) + " T3, " + std::to_string(first_order) + " first-order, " +
           std::to_string(four_inputs) + " with 4 inputs, " + std::to_string(log_route) + " on the log / exp route";
  return out;
}

// Positions where a and b differ in any bit (NaN == NaN when the bits agree).
int DifferingBits(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  int differing = 0;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k) differing += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
  return differing;
}

// 2000 random models (RandomModel: T1/T2/T3, 1-4 inputs, 2-9 MFs, random slices, every output reading,
// constant and first-order) at 40 points each: y and the regressor bit for bit equal to the portable
// backend's on every backend this CPU runs.
TEST(EvaluatorBackend, EveryBackendGivesThePortableBitsOnRandomModels) {
  BackendGuard guard;
  std::string kinds;
  const std::vector<double> portable = EvaluateRandomModels("portable", 2000, &kinds);
  std::printf("2000 models (%s), %zu values\n", kinds.c_str(), portable.size());
  EXPECT_GT(portable.size(), 1000000u);
  for (const std::string& b : SupportedBackends()) {
    const std::vector<double> values = EvaluateRandomModels(b, 2000, &kinds);
    const int differing = DifferingBits(values, portable);
    std::printf("%-8s: %d of %zu values differ from portable's bits\n", b.c_str(), differing, values.size());
    std::fflush(stdout);  // before a later test forks the program
    EXPECT_EQ(differing, 0) << b;
  }
}

// The public batches BatchLog / BatchExp / BatchPowSeries, bit for bit across the backends, on inputs that
// reach every branch: subnormals, the clamps of exp, d == 1 and subnormal powers.
TEST(EvaluatorBackend, BatchKernelsGiveThePortableBits) {
  BackendGuard guard;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 1 << 15;
  std::vector<double> positive(n), any(n);
  for (int k = 0; k < n; ++k) {
    const double v = u(rng);
    positive[static_cast<size_t>(k)] = k % 4 == 0   ? std::exp2(-1074.0 * v)
                                       : k % 4 == 1 ? v + 1e-300
                                       : k % 4 == 2 ? 1.0 - 1e-3 * v
                                                    : (k % 8 == 3 ? 1.0 : 4.9e-324 + 1e-310 * v);
    any[static_cast<size_t>(k)] = k % 3 == 0 ? -760.0 + 1480.0 * v : -5.0 + 10.0 * v;
  }
  auto run = [&](const std::string& backend) {
    SetEvaluatorBackend(backend);
    std::vector<double> out(static_cast<size_t>(5 * n));
    BatchLog(positive.data(), n, out.data());
    BatchExp(any.data(), n, out.data() + n);
    int slot = 2;
    for (double p : {0.2, 1.0 / 0.7, 2.0}) BatchPowSeries(UnitPowSeries(p), positive.data(), n, out.data() + n * slot++);
    return out;
  };
  const std::vector<double> portable = run("portable");
  for (const std::string& b : SupportedBackends()) EXPECT_EQ(DifferingBits(run(b), portable), 0) << b;
}

// What a test's program run gives under one backend: the output directory's files.
struct BackendRun {
  std::string trajectory, history, tuned;  // empty when the command does not write the file
  std::string summary;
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
  auto read = [&](const char* name) {
    const std::filesystem::path path = dir / "out" / name;
    return std::filesystem::exists(path) ? testing::ReadWhole(path.string()) : std::string();
  };
  out.trajectory = read("trajectory.csv");
  out.history = read("history.csv");
  out.tuned = read("tuned.json");
  out.summary = read("summary.json");
  std::filesystem::remove_all(dir);
  return out;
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

// The program's output bytes under every backend equal the portable backend's: `simulate` of
// tests/data/configs/short.yaml (1 s, a T2 estimator), of full.yaml and of the paper preset (a T3 estimator
// with adaptation), and a 6-evaluation `tune` of
// tests/data/specs/short.yaml (trajectory.csv, summary.json, history.csv, tuned.json).
TEST(EvaluatorBackend, SimulateAndTuneGiveThePortableBytes) {
  const std::string data = T3TUNE_TEST_DATA_DIR;
  const std::vector<std::vector<std::string>> commands = {
      {"simulate", "--config", data + "/configs/short.yaml"},
      {"simulate", "--config", data + "/configs/full.yaml"},
      {"simulate", "--preset", "paper"},
      {"tune", "--spec", data + "/specs/short.yaml", "--max-evaluations", "6", "--quiet", "--threads", "2"}};
  for (size_t c = 0; c < commands.size(); ++c) {
    const std::string tag = "run" + std::to_string(c);
    const BackendRun portable = RunUnder("portable", commands[c], tag);
    ASSERT_FALSE(portable.trajectory.empty() && portable.history.empty()) << commands[c][0];
    for (const std::string& b : SupportedBackends()) {
      const BackendRun run = RunUnder(b, commands[c], tag);
      const bool same = run.trajectory == portable.trajectory && run.history == portable.history &&
                        run.tuned == portable.tuned && run.summary == portable.summary;
      std::printf("%-8s: %s %s the portable bytes\n", b.c_str(), commands[c][2].c_str(), same ? "gives" : "does not give");
      std::fflush(stdout);  // a forked child would write the buffer again
      EXPECT_EQ(run.trajectory, portable.trajectory) << b << " " << commands[c][2];
      EXPECT_EQ(run.history, portable.history) << b << " " << commands[c][2];
      EXPECT_EQ(run.tuned, portable.tuned) << b << " " << commands[c][2];
      EXPECT_EQ(run.summary, portable.summary) << b << " " << commands[c][2];
    }
  }
}

}  // namespace
}  // namespace t3tune
