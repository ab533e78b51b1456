#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "workflows/figure.hpp"

namespace t3tune {
namespace {

TEST(Figure, QuoteEscapesQuotesAndDropsControlCharacters) {
  EXPECT_EQ(GnuplotQuote("a'b"), "'a''b'");
  EXPECT_EQ(GnuplotQuote("x\ny; system('rm')"), "'xy; system(''rm'')'");
}

TEST(Figure, DecimateKeepsEndsAndCount) {
  FigureSeries s{"s", {}, {}};
  for (int i = 0; i < 1001; ++i) {
    s.x.push_back(i);
    s.y.push_back(2.0 * i);
  }
  FigureSeries d = Decimate(s, 11);
  ASSERT_EQ(d.x.size(), 11u);
  EXPECT_EQ(d.x.front(), 0.0);
  EXPECT_EQ(d.x.back(), 1000.0);
  EXPECT_EQ(d.y[5], 1000.0);
}

TEST(Figure, WritesAPngWithAHostileTitle) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot not installed";
  const auto dir = std::filesystem::temp_directory_path() / "t3tune_figure_test";
  std::filesystem::remove_all(dir);
  const std::string path = (dir / "f.png").string();
  FigureSeries s{"sin ' \" `touch /tmp/t3tune_pwned`", {}, {}};
  for (int i = 0; i < 100; ++i) {
    s.x.push_back(0.1 * i);
    s.y.push_back(std::sin(0.1 * i));
  }
  WritePngFigure(path, {{"panel", "t", "y", {s}}, {"second", "t", "y", {s}, false}});
  std::ifstream f(path, std::ios::binary);
  char magic[8] = {};
  f.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_FALSE(std::filesystem::exists("/tmp/t3tune_pwned"));
  int others = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) others += e.path().filename() != "f.png";
  EXPECT_EQ(others, 0) << "temporary files left behind";
}

}  // namespace
}  // namespace t3tune
