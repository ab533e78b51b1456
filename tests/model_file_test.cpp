// The model file (docs/formats.md#model-file): exact round trip and one-line errors naming the file and key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune {
namespace {

const std::string kModels = std::string(T3TUNE_TEST_DATA_DIR) + "/models/";

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameBits(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(SameBits(a[i], b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
}

void ExpectSameModel(const FlsModel& a, const FlsModel& b) {
  EXPECT_EQ(a.type, b.type);
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (size_t i = 0; i < a.inputs.size(); ++i) {
    EXPECT_EQ(a.inputs[i].name, b.inputs[i].name);
    ExpectSameBits(a.inputs[i].centres, b.inputs[i].centres, "centres");
    ExpectSameBits(a.inputs[i].upper_widths, b.inputs[i].upper_widths, "upper_widths");
    ExpectSameBits(a.inputs[i].lower_widths, b.inputs[i].lower_widths, "lower_widths");
  }
  ASSERT_EQ(a.slices.size(), b.slices.size());
  for (size_t k = 0; k < a.slices.size(); ++k) {
    EXPECT_TRUE(SameBits(a.slices[k].lower_level, b.slices[k].lower_level));
    EXPECT_TRUE(SameBits(a.slices[k].upper_level, b.slices[k].upper_level));
  }
  ExpectSameBits(a.upper_rules, b.upper_rules, "rules.upper");
  ExpectSameBits(a.lower_rules, b.lower_rules, "rules.lower");
}

class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / ("t3tune_model_file_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Numbers that need all 17 digits, a negative zero, subnormals, the extremes.
FlsModel AwkwardModel() {
  FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"e1", "e3"}, {{-2, 2}, {-1, 1}}, {3, 2});
  m.inputs[0].centres = {-0.0, 1.0 / 3.0, 0.1 + 0.2};
  m.inputs[0].upper_widths = {1e300, 2.0 / 3.0, 5e-324};
  m.inputs[0].lower_widths = {1e-300, 0.6666666666666665, 5e-324};
  m.inputs[1].centres = {-1.7976931348623157e308, 123456789.12345679};
  m.slices = {{0.1, 0.30000000000000004}, {1.0 / 7.0, 1.0}};
  for (size_t l = 0; l < m.upper_rules.size(); ++l) {
    m.upper_rules[l] = std::ldexp(1.0 + 1.0 / 3.0 * static_cast<double>(l), static_cast<int>(l) * 97 - 300);
    m.lower_rules[l] = -std::nextafter(static_cast<double>(l), 100.0);
  }
  std::string why;
  EXPECT_TRUE(m.IsValid(&why)) << why;
  return m;
}

TEST(ModelFile, RoundTripIsBitExact) {
  TempDir dir;
  const FlsModel m = AwkwardModel();
  WriteModelFile(dir.File("m.json"), m);
  const FlsModel back = ReadModelFile(dir.File("m.json"));
  ExpectSameModel(m, back);
  // And once more through the JSON value itself.
  ExpectSameModel(m, ModelFromJson(nlohmann::json::parse(ModelToJson(m).dump()), "memory"));
}

TEST(ModelFile, ReadsTheCommittedExamples) {
  const FlsModel t3 = ReadModelFile(kModels + "valid_t3.json");
  EXPECT_EQ(t3.type, FlsType::kT3);
  EXPECT_EQ(t3.NumRules(), 9);
  EXPECT_EQ(t3.inputs[1].name, "e3");
  EXPECT_EQ(t3.inputs[1].lower_widths[1], 1.5);
  EXPECT_EQ(t3.slices[1].upper_level, 0.7);
  EXPECT_EQ(t3.upper_rules[8], -2.5);
  EXPECT_EQ(ReadModelFile(kModels + "valid_t1.json").type, FlsType::kT1);
}

TEST(ModelFile, ExtraKeysAreAllowed) {
  nlohmann::json j = ModelToJson(AwkwardModel());
  j["provenance"] = {{"tool", "t3tune"}};
  j["inputs"][0]["unit"] = "m";
  EXPECT_NO_THROW(ModelFromJson(j, "memory"));
}

TEST(ModelFile, RefusesToWriteAnInvalidModel) {
  TempDir dir;
  FlsModel m = AwkwardModel();
  m.inputs[0].lower_widths[1] = 1.0;  // > upper width 2/3
  try {
    WriteModelFile(dir.File("bad.json"), m);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inputs[0].lower_widths[1]"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.File("bad.json")));
}

struct Malformed {
  std::string file, expected;
};

// tests/data/models/expected_errors.txt: "file<TAB>substring" per line.
std::vector<Malformed> MalformedCases() {
  std::ifstream in(kModels + "expected_errors.txt");
  std::vector<Malformed> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t tab = line.find('\t');
    cases.push_back({line.substr(0, tab), line.substr(tab + 1)});
  }
  return cases;
}

TEST(ModelFile, MalformedFilesGiveOneLineErrorsNamingFileAndKey) {
  const std::vector<Malformed> cases = MalformedCases();
  ASSERT_GE(cases.size(), 10u);
  for (const Malformed& c : cases) {
    const std::string path = kModels + c.file;
    try {
      ReadModelFile(path);
      ADD_FAILURE() << c.file << ": no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;  // starts with the file name
      EXPECT_NE(what.find(c.expected), std::string::npos) << c.file << ": got \"" << what << "\"";
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST(ModelFile, MissingFileNamesThePath) {
  try {
    ReadModelFile(kModels + "no_such_model.json");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_model.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace t3tune
