// EP-FFD on the paper's worked example, where it needs a bin more than jampack.
#include <gtest/gtest.h>

#include "core/optimize.h"
#include "tests/core/planners/table_ii_test_util.h"

namespace jp {
namespace {

TEST(EpFfdTableII, NeedsTwoBins) {
  Result<Solution> s = Optimize(TableIIInstance(), {.planner = Planner::kEpFfd});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->bins.size(), 2u);
  EXPECT_EQ(PositionOf(s->bins[0], 0), (Point{0, 0, 0}));
  EXPECT_EQ(PositionOf(s->bins[0], 1), (Point{0, 4, 0}));
  EXPECT_EQ(PositionOf(s->bins[1], 2), (Point{0, 0, 0}));
}

}  // namespace
}  // namespace jp
