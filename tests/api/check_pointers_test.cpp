// The checker's findings named by JSON pointers into the plan document.
#include "api/check_pointers.h"

#include <gtest/gtest.h>

namespace jp::api {
namespace {

using Kind = PlanLocation::Kind;

TEST(CheckPointers, EveryLocationKindHasItsPointer) {
  EXPECT_EQ(PlanPointer({Kind::kPlacement, 1, 3}), "/bins/1/placements/3");
  EXPECT_EQ(PlanPointer({Kind::kBin, 2, 0}), "/bins/2");
  EXPECT_EQ(PlanPointer({Kind::kUnpacked, 0, 4}), "/unpacked/4");
  EXPECT_EQ(PlanPointer({Kind::kVolumeLowerBound, 0, 0}), "/stats/volume_lower_bound");
  EXPECT_EQ(PlanPointer({Kind::kTopDownBuildable, 0, 0}), "/stats/top_down_buildable");
  EXPECT_EQ(PlanPointer({Kind::kPlacement, 0, 0}, "/result"), "/result/bins/0/placements/0");
}

TEST(CheckPointers, AMissingUnitIsNamedByItsOrderLine) {
  EXPECT_EQ(PlanPointer({Kind::kItem, 0, 2}), "order /items/2");
  EXPECT_EQ(PlanPointer({Kind::kItem, 0, 2}, "/result"), "order /items/2");
}

TEST(CheckPointers, ViolationTextReadsWhereMessageOtherTail) {
  Violation v{{Kind::kPlacement, 0, 3}, "overlaps", PlanLocation{Kind::kPlacement, 0, 1}, ""};
  EXPECT_EQ(ViolationText(v), "/bins/0/placements/3: overlaps /bins/0/placements/1");
  EXPECT_EQ(ViolationText(v, "/result"),
            "/result/bins/0/placements/3: overlaps /result/bins/0/placements/1");
  Violation alone{{Kind::kBin, 1, 0}, "is empty", std::nullopt, " (remove it)"};
  EXPECT_EQ(ViolationText(alone), "/bins/1: is empty (remove it)");
}

}  // namespace
}  // namespace jp::api
