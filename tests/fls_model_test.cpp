#include <gtest/gtest.h>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {
namespace {

TEST(FlsModel, GridHasLastInputFastest) {
  FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"a", "b"}, {{-2, 2}, {-1, 1}}, {5, 3});
  std::string why;
  ASSERT_TRUE(m.IsValid(&why)) << why;
  FlsLayout layout(m);
  EXPECT_EQ(layout.num_rules, 15);
  EXPECT_EQ(layout.rule_stride[0], 3);
  EXPECT_EQ(layout.rule_stride[1], 1);
  EXPECT_EQ(layout.NumLevels(), 6);
}

}  // namespace
}  // namespace t3tune
