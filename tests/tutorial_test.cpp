// docs/tutorial.md cannot rot: every ```sh block of it runs, in order, as one shell script in an empty
// directory outside the checkout, with `t3tune` on the PATH, and must succeed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace t3tune {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> ShellBlocks(const std::string& markdown) {
  std::vector<std::string> blocks;
  std::istringstream in(markdown);
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line == "```sh") {
      inside = true;
      block.clear();
    } else if (inside && line == "```") {
      inside = false;
      blocks.push_back(block);
    } else if (inside) {
      block += line + "\n";
    }
  }
  return blocks;
}

TEST(Tutorial, ShellBlocksAreFoundInOrder) {
  EXPECT_EQ(ShellBlocks("text\n```sh\na\nb\n```\n```c\nno\n```\n```sh\nc\n```\n"),
            (std::vector<std::string>{"a\nb\n", "c\n"}));
}

TEST(Tutorial, EveryCommandRunsInAnEmptyDirectory) {
  const fs::path source = fs::weakly_canonical(fs::path(T3TUNE_TEST_DATA_DIR) / ".." / "..");
  std::ifstream doc(source / "docs" / "tutorial.md");
  ASSERT_TRUE(doc.good());
  const std::string markdown((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
  const std::vector<std::string> blocks = ShellBlocks(markdown);
  ASSERT_GE(blocks.size(), 6u);

  const fs::path dir = fs::temp_directory_path() / ("t3tune_tutorial_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path bin_dir = fs::weakly_canonical(fs::path(T3TUNE_BINARY)).parent_path();
  for (size_t i = 0; i < blocks.size(); ++i) {
    const fs::path script = dir / ("block_" + std::to_string(i) + ".sh");
    std::ofstream(script) << blocks[i];
    const fs::path log = dir / ("block_" + std::to_string(i) + ".log");
    const std::string cmd = "cd '" + dir.string() + "' && PATH='" + bin_dir.string() + "':/usr/bin:/bin sh -e '" +
                            script.string() + "' > '" + log.string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream log_in(log);
    const std::string output((std::istreambuf_iterator<char>(log_in)), std::istreambuf_iterator<char>());
    ASSERT_EQ(status, 0) << "block " << i << " of docs/tutorial.md failed:\n" << blocks[i] << "--- output:\n"
                         << output.substr(output.size() > 3000 ? output.size() - 3000 : 0);
  }
  fs::remove_all(dir);
}

// docs/library.md shows the library guide's files verbatim (the CTest test library_guide builds and runs them).
TEST(LibraryGuide, DocShowsTheBuiltExampleVerbatim) {
  const fs::path source = fs::weakly_canonical(fs::path(T3TUNE_TEST_DATA_DIR) / ".." / "..");
  const auto read = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string doc = read(source / "docs" / "library.md");
  for (const char* file : {"CMakeLists.txt", "my_robot.cpp"}) {
    const std::string text = read(source / "tests" / "library_guide" / file);
    ASSERT_FALSE(text.empty()) << file;
    EXPECT_NE(doc.find("\n" + text + "```\n"), std::string::npos) << "docs/library.md does not show " << file;
  }
}

}  // namespace
}  // namespace t3tune
