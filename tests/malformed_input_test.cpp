// Malformed input files, table-driven, one table per file kind the program reads (model JSON, log CSV, points
// CSV, simulation config YAML, tuning spec YAML, parameter file, tuned file, checkpoint). Each input goes
// through the command that reads it; the program must print exactly one printable line of bounded length
// (starting "t3tune: error: " and naming the file), exit with status 2, and write nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::string kData = T3TUNE_TEST_DATA_DIR;
constexpr size_t kMaxMessageBytes = 700;

struct Malformed {
  std::string label;
  std::string text;      // the file's contents
  std::string expected;  // a substring of the message
};

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("t3tune_malformed_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

using testing::ListTree;

// Writes each input as DIR/<input_name>, runs `command(DIR, input path)` and checks the contract. `keep` lists
// files the test put in DIR besides the input.
void ExpectAllRefused(const std::string& kind, const std::string& input_name, const std::vector<Malformed>& cases,
                      const std::function<std::vector<std::string>(const std::string&, const std::string&)>& command,
                      const std::function<void(const fs::path&)>& prepare = nullptr) {
  ASSERT_GE(cases.size(), 20u) << kind;
  for (size_t k = 0; k < cases.size(); ++k) {
    const Malformed& c = cases[k];
    const fs::path dir = Scratch(kind + std::to_string(k));
    const fs::path logs = Scratch(kind + std::to_string(k) + "_logs");
    if (prepare) prepare(dir);
    const fs::path input = dir / input_name;
    std::ofstream(input, std::ios::binary) << c.text;
    const std::vector<std::string> before = ListTree(dir);
    const testing::ProgramRun r = testing::RunT3tune(command(dir.string(), input.string()), logs.string());
    SCOPED_TRACE(kind + " case " + std::to_string(k) + " (" + c.label + "); stderr: " + r.err.substr(0, 2000));
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
    EXPECT_EQ(r.err.rfind("t3tune: error: ", 0), 0u);
    EXPECT_LE(r.err.size(), kMaxMessageBytes);
    EXPECT_NE(r.err.find(input_name), std::string::npos) << "the message does not name the file";
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << "expected: " << c.expected;
    EXPECT_TRUE(std::all_of(r.err.begin(), r.err.end(), [](char ch) { return ch == '\n' || (ch >= 0x20 && ch < 0x7f); }))
        << "unprintable bytes in the message";
    EXPECT_EQ(ListTree(dir), before) << "something was written";
    fs::remove_all(dir);
    fs::remove_all(logs);
  }
}

std::string ReadText(const std::string& path) { return testing::ReadWhole(path); }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string Nested(size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

// Malformed JSON that every JSON reader must refuse the same way.
std::vector<Malformed> JsonSyntaxCases() {
  return {{"empty file", "", "not valid JSON"},
          {"truncated", "{\"format\": ", "not valid JSON"},
          {"trailing garbage", "{} x", "not valid JSON"},
          {"binary", std::string("\x01\x02\xff\xfe\x1b[2J", 7), "not valid JSON"},
          {"100 000-deep array", Nested(100000), "nested deeper than 64 levels"},
          {"deep object", [] {
             std::string s;
             for (int k = 0; k < 5000; ++k) s += "{\"a\": ";
             return s + "1" + std::string(5000, '}');
           }(), "nested deeper than 64 levels"},
          {"number overflow", "{\"format\": 1e999}", "number out of range"},
          {"NaN literal", "{\"format\": NaN}", "not valid JSON"},
          {"top-level array", "[1, 2]", ""},
          {"top-level string", "\"t3fls/1\"", ""}};
}

std::vector<Malformed> WithJson(std::vector<Malformed> specific) {
  std::vector<Malformed> all = JsonSyntaxCases();
  all.insert(all.end(), specific.begin(), specific.end());
  return all;
}

TEST(MalformedInputTest, ModelFiles) {
  const std::string valid = ReadText(kData + "/models/valid_t1.json");
  const nlohmann::json j = nlohmann::json::parse(valid);
  const auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json m = j;
    edit(m);
    return m.dump(1);
  };
  const std::vector<Malformed> cases = WithJson({
      {"other version", with([](nlohmann::json& m) { m["format"] = "t3fls/9"; }), "format"},
      {"format not a string", with([](nlohmann::json& m) { m["format"] = {1, 2}; }), "format"},
      {"no format", with([](nlohmann::json& m) { m.erase("format"); }), "format: missing"},
      {"bad type", with([](nlohmann::json& m) { m["type"] = "t4"; }), "type"},
      {"no inputs", with([](nlohmann::json& m) { m.erase("inputs"); }), "inputs: missing"},
      {"centres not array", with([](nlohmann::json& m) { m["inputs"][0]["centres"] = 1; }), "inputs[0].centres"},
      {"width count", with([](nlohmann::json& m) { m["inputs"][0]["upper_widths"].erase(0); }), "inputs[0].upper_widths"},
      {"zero width", with([](nlohmann::json& m) { m["inputs"][1]["upper_widths"][0] = 0.0; }), "inputs[1]"},
      {"rule count", with([](nlohmann::json& m) { m["rules"]["upper"].erase(0); }), "rules"},
      {"name with escapes", with([](nlohmann::json& m) { m["inputs"][0]["centres"][0] = "\x1b[31mred\nline"; }),
       "inputs[0].centres[0]"},
      {"deep value", Replace(valid, "\"t1\"", Nested(70)), "nested deeper than 64 levels"},
  });
  const std::string points = kData + "/logs/valid_small.csv";
  ExpectAllRefused("model", "model.json", cases, [&](const std::string& dir, const std::string& in) {
    return std::vector<std::string>{"eval", "--model", in, "--points", points, "--out", dir + "/out/y.csv"};
  });
}

// CSV problems shared by the log and the points readers.
std::vector<Malformed> CsvCases(const std::string& header, const std::string& row) {
  const std::string ok = header + "\n" + row + "\n";
  const std::string first = header.substr(0, header.find(','));
  std::string wide_row = row;
  wide_row.replace(0, wide_row.find(','), std::string(1 << 20, '7') + "x");  // a 1 MB cell
  return {{"empty", "", "empty file"},
          {"only comments", "# nothing\n", "empty file"},
          {"header of numbers", "1,2,3\n", "expected a header row"},
          {"empty column name", Replace(ok, ",", ",,"), "empty column name"},
          {"duplicate column", header + "," + first + "\n" + row + ",0\n", "duplicate column '" + first + "'"},
          {"wrong cell count", ok + row + ",5\n", "cells, got"},
          {"text cell", ok + Replace(row, "0", "abc"), "'abc' is not a number"},
          {"escape in cell", ok + Replace(row, "0", "\x1b[31m"), "'\\x1b[31m' is not a number"},
          {"newline-free control", ok + Replace(row, "0", std::string("\x07\x08", 2)), "'\\x07\\x08'"},
          {"empty cell", ok + Replace(row, "0", ""), "'' is not a number"},
          {"nan", ok + Replace(row, "0", "nan"), "is not finite"},
          {"inf", ok + Replace(row, "0", "-inf"), "is not finite"},
          {"overflow", ok + Replace(row, "0", "1e999"), "is not finite"},
          {"1 MB cell", ok + wide_row + "\n", "(1048577 bytes)"},
          {"number then text", ok + Replace(row, "0", "1.5kg"), "'1.5kg' is not a number"},
          {"invalid UTF-8 cell", ok + Replace(row, "0", "\xc3\x28"), "'\\xc3(' is not a number"}};
}

TEST(MalformedInputTest, LogFiles) {
  const std::string valid = ReadText(kData + "/logs/valid_small.csv");
  const std::string header = "t,z1,z2,z3,u1,u2", row = "0,0,1,0,1,-0";
  std::vector<Malformed> cases = CsvCases(header, row);
  const std::vector<Malformed> log_specific = {
      {"missing column", Replace(valid, "t,z1,z2,z3,u1,u2", "t,z1,z2,zz,u1,u2"), "missing column 'z3'"},
      {"time decreasing", Replace(valid, "0.02,", "0.005,"), "time"},
      {"time repeated", Replace(valid, "0.02,", "0.01,"), "time"},
      {"header only", "# header only\n" + header + "\n", "rows"},
      {"three rows", header + "\n" + row + "\n0.01,0,1,0,1,0\n0.02,0,1,0,1,0\n", "rows"},
      {"column name with escape", Replace(valid, "u2", "u2\x1b[0m"), "column name 'u2\\x1b[0m' contains a control character"},
  };
  cases.insert(cases.end(), log_specific.begin(), log_specific.end());
  ExpectAllRefused("log", "log.csv", cases, [](const std::string& dir, const std::string& in) {
    return std::vector<std::string>{"identify", "--data", in, "--out", dir + "/out/model.json"};
  });
}

TEST(MalformedInputTest, PointsFiles) {
  const std::string header = "e1,e3", row = "0,0.5";
  std::vector<Malformed> cases = CsvCases(header, row);
  const std::vector<Malformed> points_specific = {
      {"missing input column", "e1,e2\n0,1\n", "missing column 'e3'"},
      {"has y", "e1,e3,y\n0,0,0\n", "has a column 'y'"},
      {"input named with escape", "e1,\x1b]0;title\x07\n0,0\n", "column name '\\x1b]0;title\\x07' contains a control character"},
      {"single column", "e1\n0\n", "missing column 'e3'"},
      {"tab separated", "e1\te3\n0\t0\n", "column name 'e1\\te3' contains a control character"},
  };
  cases.insert(cases.end(), points_specific.begin(), points_specific.end());
  const std::string model = kData + "/models/valid_t1.json";
  ExpectAllRefused("points", "points.csv", cases, [&](const std::string& dir, const std::string& in) {
    return std::vector<std::string>{"eval", "--model", model, "--points", in, "--out", dir + "/out/y.csv"};
  });
}

// YAML problems shared by the config and the spec readers.
std::vector<Malformed> YamlCases(const std::string& valid, const std::string& top_key) {
  return {{"non-scalar key", "{[1, 2]: 3}\n", "a mapping key must be a plain name"},
          {"mapping key", "? {a: 1}\n: 2\n", "a mapping key must be a plain name"},
          {"duplicate top key", valid + top_key + ": {}\n", "key '" + top_key + "' appears twice"},
          {"unclosed flow", "scenario: [1, 2\n", "YAML syntax error"},
          {"bad indentation", "a:\n  b: 1\n c: 2\n", "YAML syntax error"},
          {"tab indentation", "scenario:\n\tt_final: 1\n", "YAML syntax error"},
          {"deep nesting", std::string(20000, '[') + std::string(20000, ']') + "\n", "YAML syntax error"},
          {"invalid UTF-8 value", valid + "# ok\nx: \"\xff\xfe\"\n", "not valid UTF-8: '\\xff\\xfe'"},
          {"key with newline", "\"sce\\nnario\": 1\n", "sce\\nnario"},
          {"key with escape", "\"\x1b[31mscenario\": 1\n", "\\x1b[31mscenario"},
          {"a list", "- 1\n- 2\n", ""},
          {"unknown alias", "a: *nothing\n", "YAML syntax error"},
          {"long plain key", std::string(5000, 'k') + ": 1\n", "YAML syntax error"},
          {"long explicit key", "? " + std::string(5000, 'k') + "\n: 1\n", "'kkkk" + std::string(60, 'k') + "'... (5000 bytes)"}};
}

TEST(MalformedInputTest, SimConfigFiles) {
  const std::string valid = ReadText(kData + "/configs/short.yaml");
  std::vector<Malformed> cases = YamlCases(valid, "scenario");
  const std::vector<Malformed> config_specific = {
      {"duplicate nested key", Replace(valid, "t_final: 1.0", "t_final: 0.2\n  t_final: 0.3"), "'t_final' appears twice"},
      {"duplicate flow key", Replace(valid, "{variance: 0.01, seed: 11}", "{variance: 0.01, variance: 0.02}"),
       "'variance' appears twice"},
      {"unknown key", Replace(valid, "t_final", "t_finale"), "unknown key"},
      {"text number", Replace(valid, "1.0", "one"), "expected a number"},
      {"negative variance", Replace(valid, "0.01", "-0.01"), "must be >= 0"},
      {"infinite horizon", Replace(valid, "1.0", ".inf"), "finite"},
      {"gain not a mapping", Replace(valid, "{mu: 500}", "[500]"), "gains"},
      {"non-scalar nested key", Replace(valid, "t_final: 1.0", "[t]: 1.0"), "a mapping key must be a plain name"},
  };
  cases.insert(cases.end(), config_specific.begin(), config_specific.end());
  ExpectAllRefused("config", "config.yaml", cases, [](const std::string& dir, const std::string& in) {
    return std::vector<std::string>{"simulate", "--config", in, "--out", dir + "/out"};
  });
}

TEST(MalformedInputTest, TuningSpecFiles) {
  const std::string valid = ReadText(kData + "/specs/short.yaml");
  std::vector<Malformed> cases = YamlCases(valid, "variables");
  const std::vector<Malformed> spec_specific = {
      {"duplicate vary line", Replace(valid, "    process_noise:", "    initial_error: [[0, 0, 0]]\n    process_noise:"),
       "'initial_error' appears twice"},
      {"duplicate seed", valid + "seed: 6\n", "'seed' appears twice"},
      {"invalid UTF-8 description", Replace(valid, "test: short", "test: \xc3\x28 short"), "not valid UTF-8"},
      {"unknown algorithm", Replace(valid, "SBPLX", "SIMPLEX"), "algorithm"},
      {"no variables", Replace(valid, "variables:", "variablez:"), "unknown key"},
      {"bad bound", Replace(valid, "lower: 0.05, upper: 5.0", "lower: 6.0, upper: 5.0"), "l11"},
      {"non-scalar vary key", Replace(valid, "    initial_error:", "    [initial_error]:"),
       "a mapping key must be a plain name"},
      {"budget text", Replace(valid, "max_evaluations: 40", "max_evaluations: forty"), "max_evaluations"},
  };
  cases.insert(cases.end(), spec_specific.begin(), spec_specific.end());
  ExpectAllRefused("spec", "spec.yaml", cases, [](const std::string& dir, const std::string& in) {
    return std::vector<std::string>{"tune", "--spec", in, "--out", dir + "/out", "--quiet"};
  });
}

nlohmann::json ValidParameterFile() { return nlohmann::json::parse(ReadText(kData + "/params/default_preset_v1.json")); }

std::vector<Malformed> ParameterCases(const nlohmann::json& valid, const std::string& format) {
  const auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json m = valid;
    edit(m);
    return m.dump(1);
  };
  const std::string other = format.substr(0, format.size() - 1) + "2";
  return WithJson({
      {"other version", with([&](nlohmann::json& m) { m["format"] = other; }), "format"},
      {"format not a string", with([](nlohmann::json& m) { m["format"] = nlohmann::json::object(); }), "format"},
      {"format null", with([](nlohmann::json& m) { m["format"] = nullptr; }), "format"},
      {"no controller", with([](nlohmann::json& m) { m.erase("controller"); }), "controller"},
      {"gain text", with([](nlohmann::json& m) { m["controller"]["gains"]["mu"] = "big"; }), "mu"},
      {"gain negative", with([](nlohmann::json& m) { m["controller"]["gains"]["mu"] = -1.0; }), "mu"},
      {"no provenance", with([](nlohmann::json& m) { m.erase("provenance"); }), "provenance"},
      {"deep gain", Replace(valid.dump(1), "\"b_reg\": 0.01", "\"b_reg\": " + Nested(80)), "nested deeper"},
      {"escape in gain name", with([](nlohmann::json& m) { m["controller"]["gains"]["\x1b[1mzz"] = 1.0; }), "\\x1b[1mzz"},
      {"not an object", "[]", ""},
  });
}

TEST(MalformedInputTest, ParameterFiles) {
  ExpectAllRefused("params", "params.json", ParameterCases(ValidParameterFile(), "t3tune-params/1"),
                   [](const std::string& dir, const std::string& in) {
                     return std::vector<std::string>{"export", "--params", in, "--out", dir + "/out"};
                   });
}

TEST(MalformedInputTest, TunedFiles) {
  // A tuned.json as `t3tune tune` writes it: the controller with its estimator model inside.
  const nlohmann::json p = ValidParameterFile();
  nlohmann::json tuned = {{"format", "t3tune-tuned/1"}, {"controller", p["controller"]}, {"provenance", nlohmann::json::object()}};
  tuned["controller"]["estimator_model"] = p["model"];
  std::vector<Malformed> cases = ParameterCases(tuned, "t3tune-tuned/1");
  nlohmann::json no_model = tuned;
  no_model["controller"].erase("estimator_model");
  cases.push_back({"no estimator model", no_model.dump(), "controller.estimator_model: missing"});
  ExpectAllRefused("tuned", "tuned.json", cases, [](const std::string& dir, const std::string& in) {
    return std::vector<std::string>{"simulate", "--params", in, "--out", dir + "/out"};
  });
}

// A checkpoint of a real run of the short spec, then damaged: `tune --resume` must refuse it before working.
TEST(MalformedInputTest, CheckpointFiles) {
  const std::string spec = kData + "/specs/short.yaml";
  const fs::path run = Scratch("checkpoint_source");
  const testing::ProgramRun r = testing::RunT3tune(
      {"tune", "--spec", spec, "--out", run.string(), "--max-evaluations", "3", "--quiet", "--threads", "1"}, run.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string valid_text = ReadText((run / "checkpoint.jsonl").string());
  // The stream's lines: 0 the header, 1 the initial record, 2.. start 0's records.
  std::vector<nlohmann::json> valid;
  for (size_t pos = 0; pos < valid_text.size();) {
    const size_t end = valid_text.find('\n', pos);
    valid.push_back(nlohmann::json::parse(valid_text.substr(pos, end - pos)));
    pos = end + 1;
  }
  ASSERT_GE(valid.size(), 4u);
  const auto with = [&](const std::function<void(std::vector<nlohmann::json>&)>& edit, bool resign) {
    std::vector<nlohmann::json> lines = valid;
    edit(lines);
    if (resign) return SealCheckpointLines(lines);
    std::string text;
    for (const nlohmann::json& line : lines) text += line.dump() + "\n";
    return text;
  };
  using Lines = std::vector<nlohmann::json>;
  std::vector<Malformed> cases;
  for (const Malformed& m : JsonSyntaxCases()) {  // as the header line
    if (!m.text.empty()) cases.push_back({m.label, m.text + "\n", m.expected});
  }
  const std::vector<Malformed> specific = {
      {"empty file", "", "empty"},
      {"torn header", valid_text.substr(0, valid_text.find('\n')), ":1: incomplete header"},
      {"line not JSON", std::string(valid_text).insert(valid_text.find('\n') + 1, "{\"x\": \n"), ":2: not valid JSON"},
      {"edited cost", with([](Lines& l) { l[1]["record"]["cost"] = -5.0; }, false), ":2: checksum: does not match"},
      {"flipped digit", Replace(valid_text, "\"elapsed_seconds\":", "\"elapsed_seconds\":1"), ":2: checksum"},
      {"no checksum", with([](Lines& l) { l[2].erase("checksum"); }, false), ":3: checksum: missing"},
      {"record removed", with([](Lines& l) { l.erase(l.begin() + 2); }, false), ":3: checksum: does not match"},
      {"old version", with([](Lines& l) { l[0]["format"] = "t3tune-checkpoint/2"; }, true), ":1: format"},
      {"short scenario_costs", with([](Lines& l) { l[1]["record"]["scenario_costs"].erase(0); }, true),
       ":2: record.scenario_costs: expected 4 entries"},
      {"null cost", with([](Lines& l) { l[1]["record"]["cost"] = nullptr; }, true), ":2: record.cost"},
      {"x too long", with([](Lines& l) { l[1]["record"]["x"].push_back(1.0); }, true), ":2: record.x: expected 3"},
      {"gain out of range", with([](Lines& l) { l[1]["record"]["x"][0] = 1e6; }, true), "outside the variable's bounds"},
      {"other run", with([](Lines& l) { l[0]["identity"]["seed"] = 99; }, true), "identity.seed"},
      {"wrong record index", with([](Lines& l) { l[2]["record"]["index"] = 5; }, true), ":3: record.index"},
      {"outcomes short", with([](Lines& l) { l[1]["record"]["outcomes"] = nlohmann::json::array(); }, true),
       ":2: record.outcomes: expected 4 entries"},
  };
  cases.insert(cases.end(), specific.begin(), specific.end());
  ExpectAllRefused(
      "checkpoint", "checkpoint.jsonl", cases,
      [&](const std::string& dir, const std::string&) {
        return std::vector<std::string>{"tune", "--spec", spec, "--out", dir, "--resume", "--quiet"};
      });
  fs::remove_all(run);
}

}  // namespace
}  // namespace t3tune
