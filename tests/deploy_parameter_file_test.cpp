// The versioned parameter file (docs/deploy.md): exact round trip, and one-line refusals of malformed or
// incompatible files, each naming the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include "t3tune/deploy/c_toolchain.hpp"
#include "t3tune/deploy/parameter_file.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"

namespace t3tune {
namespace {

using nlohmann::json;

// A controller far from the defaults: every switch flipped, every gain moved inside its bounds, an estimator
// with its own structure and non-round numbers (so a lossy number format would show).
ControllerConfig UnusualController() {
  ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  c.parts.feedforward = false;
  c.parts.saturation = false;
  c.optimal_inputs = OptimalInputs::kU1;
  c.compensator_channel = CompensatorChannel::kU2;
  c.couple_u1 = true;
  c.compensator_zeta = true;
  c.anti_windup = false;
  c.sigma_dot_source = SigmaDotSource::kFiltered;
  c.adaptation_signal = AdaptationSignal::kTrackingError;
  c.estimator_target = EstimatorTarget::kPlant;
  c.compensator_normalised = true;                  // the optional laws on: every gain is in use
  c.tracking_target = TrackingTarget::kHoldManifold;
  c.ts = 2.5e-3;
  c.u_max = 7.25;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const GainInfo& info : ControllerGainInfo()) {
    const double v = info.log_scale ? info.lower * std::pow(info.upper / info.lower, unit(rng))
                                    : info.lower + (info.upper - info.lower) * unit(rng);
    c.gains.Set(info.id, v);
  }
  FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"sigma1", "z2", "e3"}, {{-1.0, 1.0}, {-3.0, 2.0}, {-2.0, 2.0}},
                                  {3, 4, 2});
  m.slices = {{0.3, 0.45}, {0.9, 1.0}};
  for (size_t l = 0; l < m.upper_rules.size(); ++l) {
    m.upper_rules[l] = std::sin(0.7 * static_cast<double>(l)) / 3.0;
    m.lower_rules[l] = std::cos(1.3 * static_cast<double>(l)) / 7.0;
  }
  m.inputs[1].centres[2] += 1.0 / 3.0;
  c.SetEstimatorModel(m);
  return c;
}

ParameterFile WithProvenance(const ControllerConfig& c) {
  ParameterFile pf;
  pf.controller = c;
  pf.provenance.date = "2025-06-01T12:00:00Z";
  pf.provenance.spec = "tuning/case_study.yaml";
  pf.provenance.seed = 18446744073709551557ULL;  // needs all 64 bits
  pf.provenance.cost = 0.1 + 0.2;
  pf.provenance.source = "t3tune tune --config case.yaml";
  return pf;
}

class ParameterFileTest : public ::testing::Test {
 protected:
  // A private directory per test (mkdtemp), so concurrent runs from several build trees cannot collide.
  void SetUp() override { dir_ = std::make_unique<ScratchDirectory>("t3tune-params-test"); }
  std::string Path(const std::string& name) const { return dir_->path() + "/" + name; }

  // Writes `j` to a file and returns the InputError message of loading it ("" when it loads).
  std::string LoadError(const json& j, const std::string& name) {
    const std::string path = Path(name);
    std::ofstream(path) << j.dump(2);
    try {
      ReadParameterFile(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  std::unique_ptr<ScratchDirectory> dir_;
};

TEST_F(ParameterFileTest, RoundTripIsExactForPresetsAndAnUnusualController) {
  for (const ControllerConfig& c : {MakeControllerConfig(ControllerPreset::kDefault),
                                    MakeControllerConfig(ControllerPreset::kPaper), UnusualController()}) {
    const ParameterFile pf = WithProvenance(c);
    const std::string path = Path("p.json");
    WriteParameterFile(path, pf);
    const ParameterFile back = ReadParameterFile(path);
    std::string difference;
    EXPECT_TRUE(SameParameterFile(pf, back, &difference)) << difference;
    // And the file is a fixed point: writing what was read gives the same bytes.
    const std::string again = Path("again.json");
    WriteParameterFile(again, back);
    std::ifstream a(path), b(again);
    const std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(ta, tb);
  }
}

TEST_F(ParameterFileTest, FileHoldsEveryGainByNameAndTheModelInTheModelFileFormat) {
  const ParameterFile pf = WithProvenance(UnusualController());
  WriteParameterFile(Path("p.json"), pf);
  const json j = ReadJsonFile(Path("p.json"));
  EXPECT_EQ(j.at("format"), kParameterFileFormat);
  EXPECT_EQ(j.at("controller").at("gains").size(), static_cast<size_t>(kNumGains));
  for (const GainInfo& info : ControllerGainInfo()) {
    EXPECT_EQ(j.at("controller").at("gains").at(info.name).get<double>(), pf.controller.gains[info.id]) << info.name;
  }
  EXPECT_EQ(j.at("model").at("format"), "t3fls/1");
  EXPECT_EQ(j.at("model").at("inputs").size(), 3u);
  EXPECT_EQ(j.at("controller").at("sigma_dot_source"), "filtered");
  EXPECT_EQ(j.at("provenance").at("seed").get<std::uint64_t>(), 18446744073709551557ULL);
  EXPECT_EQ(j.at("provenance").at("tool_version"), T3TUNE_VERSION);
}

TEST_F(ParameterFileTest, SameControllerConfigNamesTheFirstDifference) {
  const ControllerConfig a = UnusualController();
  ControllerConfig b = a;
  std::string d;
  EXPECT_TRUE(SameControllerConfig(a, b, &d));
  b.gains.Set("eta", std::nextafter(a.gains[GainId::kEta], 1e9));  // one ulp
  EXPECT_FALSE(SameControllerConfig(a, b, &d));
  EXPECT_NE(d.find("controller.gains.eta"), std::string::npos) << d;
  b = a;
  b.estimator.flat.lower_rules[5] += 1e-15;  // what Step reads, even when the model copy is stale
  EXPECT_FALSE(SameControllerConfig(a, b, &d));
  EXPECT_NE(d.find("model.rules.lower[5]"), std::string::npos) << d;
}

TEST_F(ParameterFileTest, EstimatorNumbersChangedInPlaceAreWhatIsSaved) {
  ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  c.estimator.flat.upper_rules[3] = 0.625;  // e.g. a tuner adapting the flat parameters
  c.estimator.flat.centres[1] = -0.875;
  WriteParameterFile(Path("p.json"), WithProvenance(c));
  const ControllerConfig back = LoadParameterFile(Path("p.json"));
  EXPECT_EQ(back.estimator.flat.upper_rules[3], 0.625);
  EXPECT_EQ(back.estimator.model.inputs[0].centres[1], -0.875);
}

// The malformed files are mutations of a valid one, so they stay in step with the gain table.
class MalformedParameterFileTest : public ParameterFileTest {
 protected:
  void SetUp() override {
    ParameterFileTest::SetUp();
    WriteParameterFile(Path("valid.json"), WithProvenance(MakeControllerConfig(ControllerPreset::kDefault)));
    valid_ = ReadJsonFile(Path("valid.json"));
  }
  // Asserts a one-line message naming the file and containing every fragment.
  void ExpectRefused(const json& j, const std::string& name, const std::vector<std::string>& fragments) {
    const std::string message = LoadError(j, name);
    ASSERT_FALSE(message.empty()) << name << " was accepted";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind(Path(name) + ": ", 0), 0u) << message;
    for (const std::string& f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message << " lacks " << f;
  }
  json valid_;
};

TEST_F(MalformedParameterFileTest, ValidBaseLoads) { EXPECT_EQ(LoadError(valid_, "ok.json"), ""); }

TEST_F(MalformedParameterFileTest, WrongOrMissingVersionIsRefused) {
  json j = valid_;
  j["format"] = "t3tune-params/2";
  ExpectRefused(j, "v2.json", {"format", "t3tune-params/1", "t3tune-params/2"});
  j["format"] = "t3fls/1";  // a model file is not a parameter file
  ExpectRefused(j, "model.json", {"format", "t3fls/1"});
  j.erase("format");
  ExpectRefused(j, "none.json", {"format: missing"});
  ExpectRefused(json::array({1, 2}), "array.json", {"expected a JSON object"});
}

TEST_F(MalformedParameterFileTest, MissingAndUnknownGainsAreRefused) {
  json j = valid_;
  j["controller"]["gains"].erase("eta");
  ExpectRefused(j, "missing.json", {"controller.gains.eta", "missing gain"});
  j = valid_;
  j["controller"]["gains"]["etta"] = 0.1;
  ExpectRefused(j, "unknown.json", {"controller.gains.etta", "unknown gain", "eta"});
  j = valid_;
  j["controller"]["gains"]["mu"] = "fast";
  ExpectRefused(j, "type.json", {"controller.gains.mu", "expected a number"});
}

TEST_F(MalformedParameterFileTest, OutOfRangeGainsAreRefusedWithTheirBounds) {
  const GainInfo& eta = ControllerGainInfo(GainId::kEta);
  json j = valid_;
  j["controller"]["gains"]["eta"] = -1.0;
  ExpectRefused(j, "neg.json", {"controller.gains.eta", "-1 out of range", FormatDouble(eta.lower)});
  j["controller"]["gains"]["eta"] = eta.upper * 2.0;
  ExpectRefused(j, "big.json", {"controller.gains.eta", "out of range"});
  j = valid_;
  j["controller"]["ts"] = 0.0;
  ExpectRefused(j, "ts.json", {"controller.ts", "must be finite and > 0"});
  j = valid_;
  j["controller"]["u_max"] = -3;
  ExpectRefused(j, "umax.json", {"controller.u_max"});
}

TEST_F(MalformedParameterFileTest, ModelSizesThatDisagreeAreRefused) {
  json j = valid_;
  j["model"]["rules"]["upper"].erase(0);  // 24 consequents for a 5 x 5 grid
  ExpectRefused(j, "rules.json", {"model", "rules.upper", "expected 25", "got 24"});
  j = valid_;
  j["model"]["inputs"][1]["lower_widths"].push_back(0.5);  // 6 widths for 5 centres
  ExpectRefused(j, "widths.json", {"model", "inputs[1].lower_widths", "expected 5", "got 6"});
  j = valid_;
  j["model"]["inputs"][0]["name"] = "x1";  // an FLS input the controller cannot feed
  ExpectRefused(j, "signal.json", {"model.inputs[0].name", "'x1' is not a controller signal"});
}

TEST_F(MalformedParameterFileTest, CompositionKeysAreAClosedTypedSet) {
  json j = valid_;
  j["controller"]["anti_windpu"] = true;  // a misspelt switch must not fall back to the default silently
  ExpectRefused(j, "typo.json", {"controller.anti_windpu", "unknown key"});
  j = valid_;
  j["controller"].erase("sigma_dot_source");
  ExpectRefused(j, "nokey.json", {"controller.sigma_dot_source", "missing"});
  j = valid_;
  j["controller"]["adaptation_signal"] = "sliding";
  ExpectRefused(j, "enum.json", {"controller.adaptation_signal", "prediction_error", "\"sliding\""});
  j = valid_;
  j["controller"]["parts"]["optimal"] = 1;
  ExpectRefused(j, "bool.json", {"controller.parts.optimal", "expected true or false"});
  j = valid_;
  j["controller"]["parts"]["observer"] = true;
  ExpectRefused(j, "part.json", {"controller.parts.observer", "unknown key"});
  j = valid_;
  j["provenance"]["seed"] = -4;
  ExpectRefused(j, "seed.json", {"provenance.seed"});
  j = valid_;
  j["provenance"]["notes"] = "extra provenance is information, allowed";
  EXPECT_EQ(LoadError(j, "notes.json"), "");
}

TEST_F(MalformedParameterFileTest, SyntaxErrorsNameTheLine) {
  const std::string path = Path("broken.json");
  std::ofstream(path) << "{\n  \"format\": \"t3tune-params/1\",\n  \"controller\": {,\n}\n";
  try {
    ReadParameterFile(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":3: ", 0), 0u) << e.what();
  }
}

TEST_F(ParameterFileTest, WritingRefusesWhatCouldNotBeReadBack) {
  ParameterFile pf = WithProvenance(MakeControllerConfig(ControllerPreset::kDefault));
  pf.controller.gains.SetUnchecked(GainId::kMu, -2.0);  // out of range and not the preset's value
  try {
    WriteParameterFile(Path("bad.json"), pf);
    FAIL() << "written";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("refusing to write"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("controller.gains.mu"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(Path("bad.json")));
}

TEST_F(ParameterFileTest, CommittedVersion1FilesStillLoadAndAreFixedPoints) {
  // Files written by this format version must keep loading, to the bit: a new or renamed gain or switch that
  // breaks them needs a new format version (or a reader for the old one).
  for (const char* name : {"default_preset_v1.json", "paper_preset_v1.json"}) {
    SCOPED_TRACE(name);
    const std::string golden = std::string(T3TUNE_TEST_DATA_DIR) + "/params/" + name;
    const ParameterFile pf = ReadParameterFile(golden);
    EXPECT_EQ(pf.provenance.date, "2025-06-01T00:00:00Z");
    WriteParameterFile(Path("copy.json"), pf);
    std::ifstream a(golden), b(Path("copy.json"));
    const std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(ta, tb);
  }
  EXPECT_EQ(ReadParameterFile(std::string(T3TUNE_TEST_DATA_DIR) + "/params/paper_preset_v1.json").controller.preset,
            ControllerPreset::kPaper);
}

}  // namespace
}  // namespace t3tune
