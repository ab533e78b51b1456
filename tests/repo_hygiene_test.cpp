// The repository stands alone: no tracked file points to a document outside it (the project's private
// specification or its directory). A user who clones the repository must find every definition in docs/.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace t3tune {
namespace {

namespace fs = std::filesystem;

// TEMPORARY: files the lead is rewriting (the closed loop, issue 13); the lead removes their references and
// then empties this list. Nothing else may be added here.
const std::vector<std::string> kLeadRewriteAllowList = {};

// What a file must not mention. Written with a character class so that this file does not match itself.
const std::regex kOutsideReference(R"((\.\./share[d])|(/work/share[d])|(\bS[P]EC\b))");

fs::path SourceRoot() { return fs::weakly_canonical(fs::path(T3TUNE_TEST_DATA_DIR) / ".." / ".."); }

bool Allowed(const std::string& relative) {
  return std::any_of(kLeadRewriteAllowList.begin(), kLeadRewriteAllowList.end(),
                     [&](const std::string& prefix) { return relative.rfind(prefix, 0) == 0; });
}

// The tracked files (git ls-files); in a tree without git, every file outside hidden and build directories.
std::vector<std::string> RepositoryFiles(const fs::path& root) {
  std::vector<std::string> files;
  const std::string cmd = "git -C '" + root.string() + "' ls-files -z 2>/dev/null";
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    std::string all;
    std::array<char, 4096> buf{};
    size_t n = 0;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) all.append(buf.data(), n);
    if (pclose(pipe) == 0) {
      std::stringstream ss(all);
      for (std::string f; std::getline(ss, f, '\0');) files.push_back(f);
      return files;
    }
  }
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name.rfind('.', 0) == 0 || name.rfind("build", 0) == 0 || name == "runs")) {
      it.disable_recursion_pending();
    } else if (it->is_regular_file()) {
      files.push_back(fs::relative(it->path(), root).string());
    }
  }
  return files;
}

TEST(RepoHygiene, NoFilePointsOutsideTheRepository) {
  const fs::path root = SourceRoot();
  const std::vector<std::string> files = RepositoryFiles(root);
  ASSERT_GT(files.size(), 50u) << "no repository found at " << root;
  std::vector<std::string> offenders;
  for (const std::string& f : files) {
    if (Allowed(f)) continue;
    std::ifstream in(root / f, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find('\0') != std::string::npos) continue;  // binary (PNG)
    std::istringstream lines(text);
    int number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++number;
      if (std::regex_search(line, kOutsideReference)) offenders.push_back(f + ":" + std::to_string(number) + ": " + line);
    }
  }
  std::string report;
  for (const std::string& o : offenders) report += o.substr(0, 200) + "\n";
  EXPECT_TRUE(offenders.empty()) << offenders.size() << " references to documents outside the repository:\n"
                                 << report;
}

// The check itself: the pattern catches each form a reference took, and not ordinary words.
TEST(RepoHygiene, PatternCatchesEachFormOfReference) {
  const std::string spec = std::string("SP") + "EC";
  EXPECT_TRUE(std::regex_search("see ../" + std::string("shared/") + spec + ".md", kOutsideReference));
  EXPECT_TRUE(std::regex_search("(" + spec + " section 2)", kOutsideReference));
  EXPECT_TRUE(std::regex_search(spec + " \xC2\xA7" "2", kOutsideReference));
  EXPECT_TRUE(std::regex_search("as " + spec + "'s xi_u", kOutsideReference));
  EXPECT_FALSE(std::regex_search("the tuning spec (YAML), specification", kOutsideReference));
  EXPECT_FALSE(std::regex_search("SPECTRUM", kOutsideReference));
}

}  // namespace
}  // namespace t3tune
