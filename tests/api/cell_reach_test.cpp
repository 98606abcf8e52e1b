// The reach predicate of options.cell (api/cell_reach.cpp) on the reference cells' layout: the
// EUR pallet's deck is within reach, a point far beyond the arm's length is not.
#include "api/cell_reach.h"

#include <gtest/gtest.h>

#include "executor/cell/reference_cells.h"

namespace jp::api {
namespace {

constexpr double kMetresPerTick = 0.001;  // 1 tick per mm

TEST(CellReach, ThePalletIsReachableAndFarPointsAreNot) {
  for (const std::string& name : exec::ReferenceCellNames()) {
    const exec::Cell cell = *exec::ReferenceCell(name);
    // A 400 x 300 x 200 mm box at the middle of the 1200 x 800 mm pallet, on the deck.
    EXPECT_TRUE(CellReaches(cell, kMetresPerTick, BoxAt({400, 250, 0}, {400, 300, 200}))) << name;
    // 5 m along the plan's x from the pallet's corner: beyond either arm.
    EXPECT_FALSE(CellReaches(cell, kMetresPerTick, BoxAt({5000, 250, 0}, {400, 300, 200}))) << name;
    // A top 3 m above the deck, at the pallet: beyond reach in height.
    EXPECT_FALSE(CellReaches(cell, kMetresPerTick, BoxAt({400, 250, 0}, {400, 300, 3000}))) << name;
    // The predicate is the same test for every bin.
    const PlacementPredicate accept = ReachPredicate(cell, kMetresPerTick);
    EXPECT_TRUE(accept(0, BoxAt({400, 250, 0}, {400, 300, 200})));
    EXPECT_TRUE(accept(3, BoxAt({400, 250, 0}, {400, 300, 200})));
    EXPECT_FALSE(accept(0, BoxAt({5000, 250, 0}, {400, 300, 200})));
  }
}

}  // namespace
}  // namespace jp::api
