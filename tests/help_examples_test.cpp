// Every example printed by `t3tune <command> --help` runs as printed, from an empty directory outside the
// checkout, with only `t3tune` on the PATH: the examples of one command run in order in one fresh directory,
// so an example may read what an earlier one of the same command wrote, and nothing else.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "documented_build.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kCommands = {"run",    "eval",   "compare", "plot",   "generate-log",
                                            "identify", "simulate", "replay", "tune", "export", "validate"};

std::string Capture(const std::string& cmd) {
  std::string out;
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    std::array<char, 4096> buf{};
    size_t n = 0;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
    pclose(pipe);
  }
  return out;
}

// The indented lines after the "Example..." heading of a help text, with backslash continuations joined.
std::vector<std::string> ExamplesOf(const std::string& help) {
  std::vector<std::string> examples;
  std::istringstream in(help);
  bool inside = false;
  std::string pending;
  for (std::string line; std::getline(in, line);) {
    if (!inside) {
      inside = line.rfind("Example", 0) == 0;
      continue;
    }
    if (line.rfind("  ", 0) != 0) break;
    const size_t first = line.find_first_not_of(' ');
    pending += pending.empty() ? line.substr(first) : " " + line.substr(first);
    if (!pending.empty() && pending.back() == '\\') {
      pending.pop_back();
      continue;
    }
    examples.push_back(pending);
    pending.clear();
  }
  return examples;
}

TEST(HelpExamples, EveryCommandIsCovered) {
  const std::string help = Capture(std::string(T3TUNE_BINARY) + " --help");
  for (const std::string& c : kCommands) EXPECT_NE(help.find("  " + c + " "), std::string::npos) << c;
  // No command the list above misses: every indented first word of the subcommand section is in the list.
  size_t at = help.find("Subcommands:");
  if (at == std::string::npos) at = help.find("SUBCOMMANDS:");  // the heading's case differs between CLI11 versions
  ASSERT_NE(at, std::string::npos) << help;
  std::istringstream in(help.substr(at));
  std::string line;
  std::getline(in, line);
  int listed = 0;
  while (std::getline(in, line) && line.rfind("  ", 0) == 0) {
    std::istringstream words(line);
    std::string name;
    words >> name;
    EXPECT_NE(std::find(kCommands.begin(), kCommands.end(), name), kCommands.end()) << "untested command " << name;
    ++listed;
  }
  EXPECT_EQ(listed, static_cast<int>(kCommands.size()));
}

TEST(HelpExamples, ParserJoinsContinuationsAndStopsAtProse) {
  const std::string help = "Usage\nExamples:\n  t3tune a --x 1 \\\n      --y 2\n  t3tune b\nProse.\n  not this\n";
  EXPECT_EQ(ExamplesOf(help), (std::vector<std::string>{"t3tune a --x 1  --y 2", "t3tune b"}));
}

class HelpExample : public ::testing::TestWithParam<std::string> {};

TEST_P(HelpExample, RunsAsPrintedOutsideTheCheckout) {
  const std::string command = GetParam();
  const std::string help = Capture(std::string(T3TUNE_BINARY) + " " + command + " --help");
  const std::vector<std::string> examples = ExamplesOf(help);
  ASSERT_FALSE(examples.empty()) << "no example in `t3tune " << command << " --help`:\n" << help;

  const fs::path dir = fs::temp_directory_path() / ("t3tune_help_" + command + "_" + std::to_string(getpid()));
  const fs::path source = fs::weakly_canonical(fs::path(T3TUNE_TEST_DATA_DIR) / ".." / "..");
  ASSERT_NE(dir.string().rfind(source.string(), 0), 0u) << "the temp dir is inside the checkout";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path bin_dir = fs::weakly_canonical(fs::path(T3TUNE_BINARY)).parent_path();
  // The reduced workload (tests/documented_build.hpp) skips the one example that runs the main job at its full
  // budget; the next example of `run` runs the same job on a small budget.
  const std::string full_main_job = "t3tune run --out runs/case-study";
  for (size_t i = 0; i < examples.size(); ++i) {
    if (testing::ReducedWorkload() && examples[i] == full_main_job) {
      std::printf("skipped (reduced workload): %s\n", examples[i].c_str());
      continue;
    }
    const fs::path script = dir / ("example_" + std::to_string(i) + ".sh");
    std::ofstream(script) << examples[i] << "\n";
    const fs::path log = dir / ("example_" + std::to_string(i) + ".log");
    const std::string cmd = "cd '" + dir.string() + "' && PATH='" + bin_dir.string() + "':/usr/bin:/bin sh -e '" +
                            script.string() + "' > '" + log.string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream log_in(log);
    const std::string output((std::istreambuf_iterator<char>(log_in)), std::istreambuf_iterator<char>());
    ASSERT_EQ(status, 0) << "example " << i << " of `t3tune " << command << " --help` failed:\n  " << examples[i]
                         << "\n" << output.substr(output.size() > 2000 ? output.size() - 2000 : 0);
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(AllCommands, HelpExample, ::testing::ValuesIn(kCommands),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name) if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace t3tune
