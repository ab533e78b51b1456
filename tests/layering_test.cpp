// The library's folders form one-way layers (docs/architecture.md): a file may include its own folder and the
// folders of lower layers only. The test reads every header and source under include/ and src/.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>

namespace {

namespace fs = std::filesystem;

// Lower number = lower layer. Folders of one layer may not include each other.
const std::map<std::string, int> kLayers = {{"core", 0}, {"fuzzy", 1}, {"dynamics", 2}, {"control", 3}, {"sim", 4},
                                            {"io", 5},   {"ident", 6}, {"tune", 6},     {"deploy", 6}};

TEST(Layering, EveryIncludeGoesToTheSameOrALowerLayer) {
  const fs::path root(T3TUNE_SOURCE_DIR);
  const std::regex include_re("#include \"t3tune/([a-z_]+)/");
  int files = 0;
  for (const char* top : {"include/t3tune", "src"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      if (!entry.is_regular_file()) continue;
      const fs::path rel = fs::relative(entry.path(), root / top);
      const std::string area = rel.begin()->string();
      ASSERT_TRUE(kLayers.count(area)) << "folder '" << area << "' has no layer: add it to kLayers and the docs";
      ++files;
      std::ifstream in(entry.path());
      std::string line;
      int line_no = 0;
      while (std::getline(in, line)) {
        ++line_no;
        std::smatch m;
        if (!std::regex_search(line, m, include_re)) continue;
        const std::string target = m[1];
        ASSERT_TRUE(kLayers.count(target)) << entry.path() << ":" << line_no;
        const bool ok = target == area || kLayers.at(target) < kLayers.at(area);
        EXPECT_TRUE(ok) << entry.path().string() << ":" << line_no << ": " << area << " (layer "
                        << kLayers.at(area) << ") includes " << target << " (layer " << kLayers.at(target) << ")";
      }
    }
  }
  EXPECT_GT(files, 100);
}

}  // namespace
