// FreeSpace against the paper's worked example (Agarwal et al., Table II and Fig. 4): bin
// 10x10x10, items (4,4,8), (8,4,4), (4,8,4) in that order; and its invariants.
#include "core/space/free_space.h"

#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

namespace jp {
namespace {

Box B(Length x0, Length y0, Length z0, Length x1, Length y1, Length z1) {
  return {{x0, y0, z0}, {x1, y1, z1}};
}

::testing::AssertionResult SameBoxes(std::vector<Box> got, std::vector<Box> want) {
  auto key = [](const Box& b) {
    return std::make_tuple(b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z);
  };
  auto less = [&](const Box& a, const Box& b) { return key(a) < key(b); };
  std::sort(got.begin(), got.end(), less);
  std::sort(want.begin(), want.end(), less);
  if (got == want) return ::testing::AssertionSuccess();
  auto fmt = [](const std::vector<Box>& v) {
    std::string s;
    for (const Box& b : v) {
      s += "(" + std::to_string(b.lo.x) + "," + std::to_string(b.lo.y) + "," +
           std::to_string(b.lo.z) + ")(" + std::to_string(b.hi.x) + "," + std::to_string(b.hi.y) +
           "," + std::to_string(b.hi.z) + ") ";
    }
    return s;
  };
  return ::testing::AssertionFailure() << "got " << fmt(got) << "\nwant " << fmt(want);
}

TEST(FreeSpaceTableII, Step1MatchesTheTable) {
  FreeSpace fs({10, 10, 10});
  fs.Place(BoxAt({0, 0, 0}, {4, 4, 8}));
  EXPECT_TRUE(SameBoxes(fs.boxes(),
                        {B(4, 0, 0, 10, 10, 10), B(0, 4, 0, 10, 10, 10), B(0, 0, 8, 10, 10, 10)}));
}

TEST(FreeSpaceTableII, Step2HasTheTablesBoxesPlusTheOneItem3IsPlacedIn) {
  FreeSpace fs({10, 10, 10});
  fs.Place(BoxAt({0, 0, 0}, {4, 4, 8}));
  fs.Place(BoxAt({0, 4, 0}, {8, 4, 4}));
  // Table II lists five pairs after step 2 and yet places item 3 at (4,0,4), which needs the free
  // box (4,0,4)-(10,10,10) above item 2's right half: Algorithm 2's "top" split of
  // (4,0,0)-(10,10,10) creates it and nothing contains it, so the table's list omits it.
  EXPECT_TRUE(SameBoxes(fs.boxes(),
                        {B(4, 0, 0, 10, 4, 10), B(0, 0, 8, 10, 10, 10), B(8, 0, 0, 10, 10, 10),
                         B(0, 8, 0, 10, 10, 10), B(0, 4, 4, 10, 10, 10), B(4, 0, 4, 10, 10, 10)}));
  // (4,8,0)-(10,10,10) and (8,4,0)-(10,10,10) are also produced by the split and removed as
  // contained in (0,8,0)-(10,10,10) and (8,0,0)-(10,10,10): that is removeDuplicateICP.
}

TEST(FreeSpaceTableII, Step3DiffersFromTheTableOnlyWhereTheTableIsNotMaximal) {
  FreeSpace fs({10, 10, 10});
  fs.Place(BoxAt({0, 0, 0}, {4, 4, 8}));
  fs.Place(BoxAt({0, 4, 0}, {8, 4, 4}));
  fs.Place(BoxAt({4, 0, 4}, {4, 8, 4}));
  // The table gives (0,8,0)-(4,10,10); item 3 only touches the plane y = 8, so it does not overlap
  // (0,8,0)-(10,10,10) and Algorithm 2 leaves that box whole (no item reaches y > 8).
  EXPECT_TRUE(
      SameBoxes(fs.boxes(), {B(4, 0, 0, 10, 4, 4), B(0, 0, 8, 10, 10, 10), B(8, 0, 0, 10, 10, 10),
                             B(0, 8, 0, 10, 10, 10), B(0, 4, 4, 4, 10, 10)}));
}

TEST(FreeSpace, ListIsOrderedByZThenYThenX) {
  FreeSpace fs({10, 10, 10});
  fs.Place(BoxAt({0, 0, 0}, {4, 4, 8}));
  fs.Place(BoxAt({0, 4, 0}, {8, 4, 4}));
  const auto& b = fs.boxes();
  for (std::size_t i = 1; i < b.size(); ++i) {
    EXPECT_LE(std::make_tuple(b[i - 1].lo.z, b[i - 1].lo.y, b[i - 1].lo.x),
              std::make_tuple(b[i].lo.z, b[i].lo.y, b[i].lo.x));
  }
}

TEST(FreeSpace, PruneDropsBoxesNoRemainingUnitFits) {
  FreeSpace fs({10, 10, 10});
  fs.Place(BoxAt({0, 0, 0}, {8, 10, 10}));  // leaves a 2-wide slab
  fs.Prune(3, 1);
  EXPECT_TRUE(fs.boxes().empty());
}

TEST(FreeSpace, NoFreeBoxEverOverlapsAPlacedItem) {
  FreeSpace fs({20, 20, 20});
  std::vector<Box> placed = {BoxAt({0, 0, 0}, {7, 5, 3}), BoxAt({7, 0, 0}, {6, 9, 4}),
                             BoxAt({0, 5, 0}, {5, 5, 8}), BoxAt({0, 0, 3}, {7, 5, 2})};
  for (const Box& p : placed) fs.Place(p);
  for (const Box& f : fs.boxes()) {
    for (const Box& p : placed) EXPECT_FALSE(Overlaps(f, p));
    for (const Box& g : fs.boxes()) {
      if (&f != &g) EXPECT_FALSE(Contains(g, f));
    }
  }
}

}  // namespace
}  // namespace jp
