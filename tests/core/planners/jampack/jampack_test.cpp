// The paper's worked example (Agarwal et al., Table II and Fig. 4): bin 10x10x10, items
// (4,4,8), (8,4,4), (4,8,4) in that order, fixed orientation, no support rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>
#include <tuple>

#include "core/optimize.h"
#include "core/space/free_space.h"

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

Instance TableIIInstance() {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"red", {4, 4, 8}, 1, 0, Rotation::kNone});
  b.AddItem({"blue", {8, 4, 4}, 1, 0, Rotation::kNone});
  b.AddItem({"green", {4, 8, 4}, 1, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0.0, .sort_items = false});
  Result<Instance> in = std::move(b).Build();
  EXPECT_TRUE(in.ok()) << in.status().ToString();
  return std::move(in).value();
}

Point PositionOf(const PackedBin& bin, int item) {
  for (const Placement& p : bin.placements) {
    if (p.item == item) return p.position;
  }
  ADD_FAILURE() << "item " << item << " not in bin";
  return {};
}

TEST(JampackTableII, PacksAllThreeInOneBinAtTheTablesPositions) {
  Result<Solution> s = Optimize(TableIIInstance(), {.planner = Planner::kJampack});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->bins.size(), 1u);
  EXPECT_EQ(PositionOf(s->bins[0], 0), (Point{0, 0, 0}));
  EXPECT_EQ(PositionOf(s->bins[0], 1), (Point{0, 4, 0}));
  EXPECT_EQ(PositionOf(s->bins[0], 2), (Point{4, 0, 4}));
  EXPECT_TRUE(s->unpacked.empty());
}

TEST(EpFfdTableII, NeedsTwoBins) {
  Result<Solution> s = Optimize(TableIIInstance(), {.planner = Planner::kEpFfd});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->bins.size(), 2u);
  EXPECT_EQ(PositionOf(s->bins[0], 0), (Point{0, 0, 0}));
  EXPECT_EQ(PositionOf(s->bins[0], 1), (Point{0, 4, 0}));
  EXPECT_EQ(PositionOf(s->bins[1], 2), (Point{0, 0, 0}));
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

TEST(Orientations, CountsPerRotationRule) {
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kAny).size(), 6u);
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kUpright).size(), 2u);
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kNone).size(), 1u);
  EXPECT_EQ(AllowedOrientations({2, 2, 3}, Rotation::kAny).size(), 3u);
  EXPECT_EQ(AllowedOrientations({2, 2, 2}, Rotation::kAny).size(), 1u);
  EXPECT_EQ(AllowedOrientations({2, 2, 3}, Rotation::kUpright).size(), 1u);
  for (const Dims& d : AllowedOrientations({1, 2, 3}, Rotation::kUpright)) EXPECT_EQ(d[2], 3);
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kAny)[0], (Dims{1, 2, 3}));  // given first
}

TEST(JampackRotation, UsesARotationWhenTheGivenOneDoesNotFit) {
  InstanceBuilder b;
  b.SetBin({{10, 4, 4}});
  b.AddItem({"long", {4, 10, 4}, 1, 0, Rotation::kAny});
  b.AddItem({"stiff", {4, 10, 4}, 1, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0.0});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {});
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->bins.size(), 1u);
  EXPECT_EQ(s->bins[0].placements[0].size, (Dims{10, 4, 4}));
  ASSERT_EQ(s->unpacked.size(), 1u);
  EXPECT_EQ(s->unpacked[0].item, 1);
}

TEST(JampackSupport, RefusesOverhangBelowMinSupport) {
  // A 6x10 base item on a 4-wide block: only 40 % supported; with min_support 0.75 it must go
  // on the floor beside it instead.
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"block", {4, 10, 5}, 1, 0, Rotation::kNone});
  b.AddItem({"plate", {6, 10, 2}, 1, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0.75, .sort_items = false});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {});
  ASSERT_TRUE(s.ok());
  for (const Placement& p : s->bins[0].placements) EXPECT_GE(p.support, 0.75);
}

TEST(JampackWeight, OpensANewBinAtMaxWeight) {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}, 10.0});
  b.AddItem({"heavy", {2, 2, 2}, 3, 4.0, Rotation::kAny});
  b.SetOptions({.min_support = 0.0});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->bins.size(), 2u);
}

TEST(RunControl, CancelAndDeadlineStopThePlanner) {
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}});
  b.AddItem({"a", {10, 10, 10}, 5000, 0, Rotation::kAny});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Params cancel{.progress = [](std::int64_t placed, std::int64_t) { return placed < 100; }};
  EXPECT_EQ(Optimize(*in, cancel).status().code(), StatusCode::kCancelled);
  Params late{.time_budget = std::chrono::milliseconds(1),
              .progress = [](std::int64_t, std::int64_t) {
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
                return true;
              }};
  EXPECT_EQ(Optimize(*in, late).status().code(), StatusCode::kDeadlineExceeded);
}

}  // namespace
}  // namespace jp
