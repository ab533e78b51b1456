// Identification with first-order (Takagi-Sugeno) consequents (identify.hpp, consequent_least_squares.hpp):
// - least squares recovers a function the TS model represents exactly (a plane, and a TS model itself) to
//   1e-10, which constant consequents cannot;
// - on the smooth robot's F (3 inputs, uniform samples), TS with 3 MFs per input beats constant consequents
//   with 3 MFs on fresh samples (holdout RMSE against F) by a measured factor;
// - the model selection tries the consequent order as a grid dimension;
// - the model file round trip (format 2) and the old format 1 still read; `t3tune eval` of a TS model file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "cli_run.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/consequent_least_squares.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/fls_parameter_vector.hpp"
#include "t3tune/ident/fls_regularisation.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/ident/model_selection.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune {
namespace {

std::vector<double> RandomInputs(int n, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<double> x(static_cast<size_t>(n * count));
  for (double& v : x) v = u(rng);
  return x;
}

// Fits the consequents of `structure` (fixed MFs) to y by least squares; returns the model. The only prior is
// the tie wbar = wlow (weight 1e-8 per sample): the upper and lower columns of T2 / T3 are not independent,
// and a target with tied consequents (the plane, or a tied TS model) satisfies the tie exactly, so the
// prior does not bias the fit.
FlsModel FitOnGrid(const FlsModel& structure, const std::vector<double>& x, const std::vector<double>& y) {
  FlsParameterVector pv(structure);
  std::vector<double> shape(static_cast<size_t>(pv.ShapeSize())), cons(static_cast<size_t>(pv.ConsequentSize()));
  pv.FromModel(structure, shape.data(), cons.data());
  FlsRegularisation tie_only;
  tie_only.smoothing = tie_only.interaction = tie_only.ridge = tie_only.shape = 0.0;
  tie_only.tie = 1e-8;
  EXPECT_TRUE(FitConsequents(pv, shape.data(), x.data(), y.data(), static_cast<int>(y.size()),
                             ConsequentPrior(pv, tie_only, static_cast<int>(y.size())), cons.data()));
  return pv.ToModel(shape.data(), cons.data());
}

double MaxError(const FlsModel& m, const std::vector<double>& x, const std::vector<double>& y) {
  FlsEvaluator eval(m);
  double e = 0.0;
  for (size_t k = 0; k < y.size(); ++k) e = std::max(e, std::fabs(eval.Evaluate(&x[k * m.inputs.size()]) - y[k]));
  return e;
}

// y = 0.5 + 2 x1 - 3 x2 is one plane: every rule of a TS model can carry it (the normalised firings sum to 1),
// so least squares reproduces it to rounding; constant consequents cannot.
TEST(IdentFirstOrder, LeastSquaresRecoversAPlaneExactly) {
  const std::vector<double> x = RandomInputs(2, 400, 1);
  std::vector<double> y;
  for (size_t k = 0; k < 400; ++k) y.push_back(0.5 + 2.0 * x[2 * k] - 3.0 * x[2 * k + 1]);
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    SCOPED_TRACE(FlsTypeToString(type));
    const FlsModel grid = FlsModel::MakeGrid(type, {"x1", "x2"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {3, 3});
    const FlsModel ts = FitOnGrid(grid.WithFirstOrderConsequents(), x, y);
    EXPECT_LT(MaxError(ts, x, y), 1e-10);
    EXPECT_GT(MaxError(FitOnGrid(grid, x, y), x, y), 0.1);
  }
}

// A TS model with random (tied) consequents is recovered: its values to 1e-10.
TEST(IdentFirstOrder, LeastSquaresRecoversATsModel) {
  const std::vector<double> x = RandomInputs(2, 600, 2);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    SCOPED_TRACE(FlsTypeToString(type));
    FlsModel truth = FlsModel::MakeGrid(type, {"x1", "x2"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {3, 3}).WithFirstOrderConsequents();
    for (size_t k = 0; k < truth.upper_rules.size(); ++k) {
      truth.upper_rules[k] = u(rng);
      truth.lower_rules[k] = truth.upper_rules[k];
    }
    FlsEvaluator eval(truth);
    std::vector<double> y;
    for (size_t k = 0; k < 600; ++k) y.push_back(eval.Evaluate(&x[2 * k]));
    const FlsModel fitted = FitOnGrid(truth, x, y);
    EXPECT_LT(MaxError(fitted, x, y), 1e-10);
    // T1's consequent columns are independent on this grid: the consequents themselves come back (T2 and T3
    // have directions of upper against lower consequents that the data do not see).
    if (type == FlsType::kT1) {
      for (size_t k = 0; k < truth.upper_rules.size(); ++k) EXPECT_NEAR(fitted.upper_rules[k], truth.upper_rules[k], 1e-9);
    }
  }
}

IdentLog SmoothRobotLog(std::uint64_t seed) {
  DatasetOptions g;
  g.num_experiments = 40;
  g.seed = seed;
  return ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot("smooth"))), "smooth seed " + std::to_string(seed));
}

// The smooth robot's F (SyntheticRobot("smooth")) sampled uniformly on [-2, 2]^3, y = F + noise of std 0.01,
// in blocks of 50 samples of which every 5th is validation (as IdentSplitOptions would cut a log).
double SmoothF(const double* z) { return std::sin(z[0]) + 0.5 * z[1] * z[1] - 0.3 * z[0] * z[1] + 0.5 * std::tanh(z[2]); }

IdentData SmoothSamples(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  IdentData d;
  d.source = "smooth F seed " + std::to_string(seed);
  d.input_names = {"z1", "z2", "z3"};
  for (int k = 0; k < n; ++k) {
    const double z[3] = {u(rng), u(rng), u(rng)};
    d.x.insert(d.x.end(), z, z + 3);
    d.truth.push_back(SmoothF(z));
    d.y.push_back(SmoothF(z) + noise(rng));
    d.t.push_back(0.01 * k);
    d.validation.push_back((k / 50) % 5 == 4);
  }
  // The output-error view of the report integrates z3; these samples have no dynamics (z2 = u1 = 0).
  d.z3.assign(static_cast<size_t>(n), 0.0);
  d.z3_smooth = d.z2 = d.u1 = d.z3;
  d.num_segments = 1;
  d.Finalise();
  return d;
}


// T1 with 3 MFs per input, the default options (shapes fitted by variable projection, first order with Jet
// shape derivatives), 2000 samples; scored against F on 2000 fresh samples (another seed). Measured:
// constant 0.0815, first order 0.00846 (9.6x); with the MFs left on the grid 0.127 and 0.0417 (3.1x).
TEST(IdentFirstOrder, BeatsConstantConsequentsOnASmoothFsHoldout) {
  const IdentData d = SmoothSamples(2000, 1), fresh = SmoothSamples(2000, 2);
  IdentifyOptions o;
  o.type = FlsType::kT1;
  o.mfs = {3};
  o.max_iterations = 30;
  IdentifySummary sc, st;
  const FlsModel constant = FitIdentData(d, o, &sc);
  o.consequents = ConsequentOrder::kFirstOrder;
  const FlsModel ts = FitIdentData(d, o, &st);
  EXPECT_EQ(ts.consequent_order, ConsequentOrder::kFirstOrder);
  EXPECT_EQ(st.num_parameters, 2 * 9 + 27 * 4);
  const double rc = TruthRmse(constant, fresh), rt = TruthRmse(ts, fresh);
  std::printf("[ holdout ] smooth F, T1 3 MFs, 2000 samples: constant %.4g, first-order %.4g (ratio %.3g)\n", rc, rt,
              rc / rt);
  EXPECT_GT(rc / rt, 5.0);
  EXPECT_LT(rt, 0.02);
}

// Selection: the consequent order is a grid dimension; the candidates and the table carry it.
TEST(IdentFirstOrder, SelectionTriesBothConsequentOrders) {
  SelectionOptions o;
  o.types = {FlsType::kT1};
  o.mfs = {2, 3};
  o.regularisations = {1e-8};
  o.consequents = {ConsequentOrder::kConstant, ConsequentOrder::kFirstOrder};
  o.folds = 3;
  o.base.max_iterations = 10;
  const IdentData d = PrepareIdentData(SmoothRobotLog(3), o.base.inputs, o.base.differentiator, o.base.split);
  const SelectionResult r = SelectModel(d, o);
  ASSERT_EQ(r.candidates.size(), 4u);
  int first_order = 0;
  for (const CandidateResult& c : r.candidates) {
    EXPECT_TRUE(c.evaluated);
    first_order += c.candidate.consequents == ConsequentOrder::kFirstOrder;
  }
  EXPECT_EQ(first_order, 2);
  const CandidateResult& chosen = r.candidates[static_cast<size_t>(r.chosen)];
  EXPECT_EQ(r.model.consequent_order, chosen.candidate.consequents);
  EXPECT_EQ(r.TableCsv().substr(0, 40), "type,mfs,regularisation,method,consequen");
  EXPECT_NE(chosen.candidate.Name().find("first-order"), std::string::npos) << chosen.candidate.Name();
}

// --- The model file. ---

class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / ("t3tune_ts_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(ModelFileFirstOrder, RoundTripIsBitExactInFormat2) {
  TempDir dir;
  FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"e1", "e3"}, {{-2, 2}, {-1, 1}}, {3, 2}).WithFirstOrderConsequents();
  for (size_t k = 0; k < m.upper_rules.size(); ++k) {
    m.upper_rules[k] = 1.0 / (3.0 + static_cast<double>(k));
    m.lower_rules[k] = -std::ldexp(1.0 / 7.0, static_cast<int>(k));
  }
  m.output_reading = OutputReading::kCrossWeighted;
  WriteModelFile(dir.File("m.json"), m);
  const nlohmann::json j = ReadJsonFile(dir.File("m.json"));
  EXPECT_EQ(j.at("format"), "t3fls/2");
  EXPECT_EQ(j.at("consequents"), "first-order");
  EXPECT_EQ(j.at("output_reading"), "cross-weighted");
  const FlsModel back = ReadModelFile(dir.File("m.json"));
  EXPECT_EQ(back.consequent_order, ConsequentOrder::kFirstOrder);
  EXPECT_EQ(back.output_reading, OutputReading::kCrossWeighted);
  EXPECT_TRUE(SameBits(back.upper_rules, m.upper_rules));
  EXPECT_TRUE(SameBits(back.lower_rules, m.lower_rules));
  const double x[2] = {0.3, -0.2};
  EXPECT_EQ(FlsEvaluator(back).Evaluate(x), FlsEvaluator(m).Evaluate(x));
}

// A constant-consequent model is still written as format 1 with exactly its keys, and format 1 files read.
TEST(ModelFileFirstOrder, ConstantModelsKeepFormat1) {
  FlsModel m = FlsModel::MakeGrid(FlsType::kT1, {"x"}, {{0.0, 1.0}}, {2});
  m.upper_rules = m.lower_rules = {0.5, -1.0};
  EXPECT_EQ(ModelToJson(m).dump(),
            "{\"format\":\"t3fls/1\",\"inputs\":[{\"centres\":[0.0,1.0],\"lower_widths\":[1.5,1.5],\"name\":\"x\","
            "\"upper_widths\":[1.5,1.5]}],\"rules\":{\"lower\":[0.5,-1.0],\"upper\":[0.5,-1.0]},"
            "\"slices\":[[1.0,1.0]],\"type\":\"t1\"}");
  const std::string models = std::string(T3TUNE_TEST_DATA_DIR) + "/models/";
  const FlsModel old = ReadModelFile(models + "valid_t3.json");
  EXPECT_EQ(old.consequent_order, ConsequentOrder::kConstant);
  EXPECT_EQ(old.output_reading, OutputReading::kOwnLevel);
  // The committed format-2 example is the hand-derived T2 model of tests/fls_first_order_test.cpp.
  const FlsModel ts = ReadModelFile(models + "valid_t2_first_order.json");
  const double x = 0.25;
  EXPECT_NEAR(FlsEvaluator(ts).Evaluate(&x), 1.625 / 1.5, 1e-15);
}

TEST(ModelFileFirstOrder, EvalCommandEvaluatesATsModelFile) {
  TempDir dir;
  const std::string model = std::string(T3TUNE_TEST_DATA_DIR) + "/models/valid_t2_first_order.json";
  {
    std::FILE* f = std::fopen(dir.File("p.csv").c_str(), "w");
    std::fputs("x\n0.25\n0.75\n", f);
    std::fclose(f);
  }
  const testing::ProgramRun run =
      testing::RunT3tune({"eval", "--model", model, "--points", dir.File("p.csv"), "--out", dir.File("y.csv")},
                         dir.File(""));
  ASSERT_EQ(run.status, 0) << run.err;
  const CsvTable y = ReadCsv(dir.File("y.csv"));
  FlsEvaluator eval(ReadModelFile(model));
  const double x0 = 0.25, x1 = 0.75;
  EXPECT_EQ(y.Column("y", "")[0], eval.Evaluate(&x0));
  EXPECT_EQ(y.Column("y", "")[1], eval.Evaluate(&x1));
  EXPECT_NEAR(y.Column("y", "")[0], 1.625 / 1.5, 1e-15);
}

// `t3tune identify --consequents first-order` writes a format-2 model; a bad order is one line, exit 2.
TEST(IdentFirstOrder, IdentifyCommandWritesAFirstOrderModel) {
  TempDir dir;
  const std::string log = std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.1.csv";
  const testing::ProgramRun run =
      testing::RunT3tune({"identify", "--data", log, "--out", dir.File("m.json"), "--mfs", "2", "--max-iterations",
                          "3", "--consequents", "first-order", "--output-reading", "cross-weighted"},
                         dir.File(""));
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = ReadJsonFile(dir.File("m.json"));
  EXPECT_EQ(j.at("format"), "t3fls/2");
  EXPECT_EQ(j.at("consequents"), "first-order");
  EXPECT_EQ(j.at("output_reading"), "cross-weighted");
  EXPECT_EQ(j.at("rules").at("upper").size(), 8u * 4u);  // 2 x 2 x 2 rules, c0 and 3 slopes each
  const testing::ProgramRun bad = testing::RunT3tune(
      {"identify", "--data", log, "--out", dir.File("bad.json"), "--consequents", "second-order"}, dir.File(""));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--consequents: expected one of constant, first-order, got 'second-order'"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("bad.json")));
}

}  // namespace
}  // namespace t3tune
