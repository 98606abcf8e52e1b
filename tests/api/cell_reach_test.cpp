// The reach predicate of options.cell (api/cell_reach.cpp) on the reference cells' layout: the
// EUR pallet's deck is within reach, a point far beyond the arm's length is not, and the
// descent from above must be free of the boxes already placed.
#include "api/cell_reach.h"

#include <gtest/gtest.h>

#include <vector>

#include "executor/cell/reference_cells.h"

namespace jp::api {
namespace {

constexpr double kMetresPerTick = 0.001;  // 1 tick per mm
const Dims kPallet{1200, 800, 2000};

TEST(CellReach, ThePalletIsReachableAndFarPointsAreNot) {
  for (const std::string& name : exec::ReferenceCellNames()) {
    const exec::Cell cell = *exec::ReferenceCell(name);
    // A 400 x 300 x 200 mm box at the middle of the 1200 x 800 mm pallet, on the deck.
    EXPECT_TRUE(CellReaches(cell, kMetresPerTick, kPallet, BoxAt({400, 250, 0}, {400, 300, 200})))
        << name;
    // 5 m along the plan's x from the pallet's corner: beyond either arm.
    EXPECT_FALSE(CellReaches(cell, kMetresPerTick, kPallet, BoxAt({5000, 250, 0}, {400, 300, 200})))
        << name;
    // A top 3 m above the deck, at the pallet: beyond reach in height.
    EXPECT_FALSE(CellReaches(cell, kMetresPerTick, kPallet, BoxAt({400, 250, 0}, {400, 300, 3000})))
        << name;
    // The predicate is the same test for every bin.
    const PlacementPredicate accept = ReachPredicate(cell, kMetresPerTick, kPallet);
    EXPECT_TRUE(accept(0, BoxAt({400, 250, 0}, {400, 300, 200}), {}));
    EXPECT_TRUE(accept(3, BoxAt({400, 250, 0}, {400, 300, 200}), {}));
    EXPECT_FALSE(accept(0, BoxAt({5000, 250, 0}, {400, 300, 200}), {}));
  }
}

// Placed boxes: neighbours touching the target on the deck (exact contact is allowed) and a
// box elsewhere leave the approach free; a box over the target's footprint, below the
// approach height, blocks the descent.
TEST(CellReach, TheDescentFromAboveMustMissThePlacedBoxes) {
  const Box target = BoxAt({400, 250, 0}, {400, 300, 200});
  const std::vector<Box> neighbours{BoxAt({0, 250, 0}, {400, 300, 200}),
                                    BoxAt({800, 250, 0}, {400, 300, 200}),
                                    BoxAt({400, 0, 0}, {400, 250, 200})};
  const std::vector<Box> above{BoxAt({0, 0, 0}, {200, 200, 250}),
                               BoxAt({300, 200, 250}, {600, 400, 20})};
  for (const std::string& name : exec::ReferenceCellNames()) {
    const exec::Cell cell = *exec::ReferenceCell(name);
    EXPECT_TRUE(CellReaches(cell, kMetresPerTick, kPallet, target, neighbours)) << name;
    EXPECT_TRUE(CellReaches(cell, kMetresPerTick, kPallet, target, {above.data(), 1})) << name;
    EXPECT_FALSE(CellReaches(cell, kMetresPerTick, kPallet, target, above)) << name;
    const PlacementPredicate accept = ReachPredicate(cell, kMetresPerTick, kPallet);
    EXPECT_FALSE(accept(0, target, above)) << name;
  }
}

}  // namespace
}  // namespace jp::api
