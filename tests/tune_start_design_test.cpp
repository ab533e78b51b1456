#include <gtest/gtest.h>

#include <set>

#include "t3tune/tune/start_design.hpp"

namespace t3tune {
namespace {

TEST(TuneStartDesign, SplitMix64ReferenceValues) {
  // First outputs of the reference implementation (Vigna's splitmix64.c): seed 0 starts 0xe220a8397b1dcdaf.
  std::uint64_t z = 0;
  EXPECT_EQ(SplitMix64(&z), 0xe220a8397b1dcdafULL);
  std::uint64_t s = 1234567;
  EXPECT_EQ(SplitMix64(&s), 6457827717110365317ULL);
  EXPECT_EQ(SplitMix64(&s), 3203168211198807973ULL);
  EXPECT_EQ(SplitMix64(&s), 9817491932198370423ULL);
}

TEST(TuneStartDesign, FirstStartIsTheInitialPointTheRestALatinHypercube) {
  const std::vector<double> u0 = {0.3, 0.9, 0.5};
  const int n = 9;
  const auto d = MakeStartDesign(u0, n, 42);
  ASSERT_EQ(d.size(), 9u);
  EXPECT_EQ(d[0], u0);
  for (size_t dim = 0; dim < u0.size(); ++dim) {
    std::set<int> strata;
    for (int i = 1; i < n; ++i) {
      const double v = d[static_cast<size_t>(i)][dim];
      ASSERT_GE(v, 0.0);
      ASSERT_LT(v, 1.0);
      strata.insert(static_cast<int>(v * (n - 1)));
    }
    EXPECT_EQ(strata.size(), static_cast<size_t>(n - 1)) << "dimension " << dim << " misses a stratum";
  }
}

TEST(TuneStartDesign, SeedDeterminesTheDesign) {
  const std::vector<double> u0 = {0.5, 0.5};
  EXPECT_EQ(MakeStartDesign(u0, 5, 7), MakeStartDesign(u0, 5, 7));
  EXPECT_NE(MakeStartDesign(u0, 5, 7), MakeStartDesign(u0, 5, 8));
  EXPECT_EQ(MakeStartDesign(u0, 1, 7).size(), 1u);
  EXPECT_THROW(MakeStartDesign(u0, 0, 7), std::invalid_argument);
}

}  // namespace
}  // namespace t3tune
