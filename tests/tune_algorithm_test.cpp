#include <gtest/gtest.h>

#include "t3tune/tune/tune_algorithm.hpp"

namespace t3tune {
namespace {

TEST(TuneAlgorithm, EveryNameRoundTrips) {
  const TuneAlgorithm all[] = {TuneAlgorithm::kBobyqa, TuneAlgorithm::kSbplx,  TuneAlgorithm::kCobyla,
                               TuneAlgorithm::kNelderMead, TuneAlgorithm::kCrs2, TuneAlgorithm::kIsres,
                               TuneAlgorithm::kDirect, TuneAlgorithm::kEsch};
  for (TuneAlgorithm a : all) {
    TuneAlgorithm b = TuneAlgorithm::kEsch == a ? TuneAlgorithm::kBobyqa : TuneAlgorithm::kEsch;
    ASSERT_TRUE(StringToTuneAlgorithm(TuneAlgorithmToString(a), &b)) << TuneAlgorithmToString(a);
    EXPECT_EQ(a, b);
  }
  EXPECT_EQ(TuneAlgorithmNames(), "BOBYQA, SBPLX, COBYLA, NELDERMEAD, CRS2, ISRES, DIRECT, ESCH");
}

TEST(TuneAlgorithm, ParsingIgnoresCaseDashesAndUnderscores) {
  TuneAlgorithm a = TuneAlgorithm::kBobyqa;
  ASSERT_TRUE(StringToTuneAlgorithm("nelder-mead", &a));
  EXPECT_EQ(a, TuneAlgorithm::kNelderMead);
  ASSERT_TRUE(StringToTuneAlgorithm("Nelder_Mead", &a));
  EXPECT_EQ(a, TuneAlgorithm::kNelderMead);
  ASSERT_TRUE(StringToTuneAlgorithm("crs2", &a));
  EXPECT_EQ(a, TuneAlgorithm::kCrs2);
  a = TuneAlgorithm::kSbplx;
  EXPECT_FALSE(StringToTuneAlgorithm("LBFGS", &a));
  EXPECT_FALSE(StringToTuneAlgorithm("", &a));
  EXPECT_EQ(a, TuneAlgorithm::kSbplx);  // untouched on failure
}

TEST(TuneAlgorithm, GlobalOnesAreTheFourGlobalOnes) {
  EXPECT_FALSE(IsGlobalAlgorithm(TuneAlgorithm::kBobyqa));
  EXPECT_FALSE(IsGlobalAlgorithm(TuneAlgorithm::kNelderMead));
  EXPECT_TRUE(IsGlobalAlgorithm(TuneAlgorithm::kCrs2));
  EXPECT_TRUE(IsGlobalAlgorithm(TuneAlgorithm::kIsres));
  EXPECT_TRUE(IsGlobalAlgorithm(TuneAlgorithm::kDirect));
  EXPECT_TRUE(IsGlobalAlgorithm(TuneAlgorithm::kEsch));
}

}  // namespace
}  // namespace t3tune
