#include "core/check/sequence.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace jp {
namespace {

Placement At(Length x, Length y, Length z, Length dx, Length dy, Length dz) {
  Placement p;
  p.position = {x, y, z};
  p.size = {dx, dy, dz};
  return p;
}

// Applies an order to the placements' sequence numbers, as Optimize does.
std::vector<Placement> Sequenced(std::vector<Placement> ps, const std::vector<int>& order) {
  for (int k = 0; k < static_cast<int>(order.size()); ++k) ps[order[k]].sequence = k;
  return ps;
}

bool IsPermutation(const std::vector<int>& order, int n) {
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> expected(n);
  std::iota(expected.begin(), expected.end(), 0);
  return sorted == expected;
}

// All-pairs reference for the property the order must have.
bool BruteForceBuildable(const std::vector<Placement>& ps) {
  for (const Placement& a : ps) {
    for (const Placement& b : ps) {
      if (FootprintOverlap(BoxAt(a.position, a.size), BoxAt(b.position, b.size)) == 0) continue;
      if (a.position.z + a.size[2] <= b.position.z && a.sequence >= b.sequence) return false;
    }
  }
  return true;
}

TEST(PlacementOrder, EmptyBin) { EXPECT_TRUE(PlacementOrder({}).empty()); }

TEST(PlacementOrder, StackIsBottomUp) {
  std::vector<Placement> ps = {At(0, 0, 20, 10, 10, 5), At(0, 0, 0, 10, 10, 10),
                               At(2, 2, 10, 5, 5, 10)};
  EXPECT_EQ(PlacementOrder(ps), (std::vector<int>{1, 2, 0}));
}

TEST(PlacementOrder, FloorItemsInYThenXOrder) {
  std::vector<Placement> ps = {At(10, 10, 0, 5, 5, 5), At(10, 0, 0, 5, 5, 5), At(0, 10, 0, 5, 5, 5),
                               At(0, 0, 0, 5, 5, 5)};
  EXPECT_EQ(PlacementOrder(ps), (std::vector<int>{3, 1, 2, 0}));
}

TEST(PlacementOrder, PushedAgainstXNeighbourComesAfterIt) {
  // B has the lower y, so (z, y, x) alone would take it first; A touches B's -x face.
  std::vector<Placement> ps = {At(0, 5, 0, 10, 10, 10), At(10, 0, 0, 10, 10, 10)};
  EXPECT_EQ(PlacementOrder(ps), (std::vector<int>{0, 1}));
}

TEST(PlacementOrder, PushedAgainstYNeighbourComesAfterIt) {
  // A floats at z=2, so (z, y, x) alone would take B first; A touches B's -y face.
  std::vector<Placement> ps = {At(5, 0, 2, 10, 10, 10), At(0, 10, 0, 10, 10, 10)};
  EXPECT_EQ(PlacementOrder(ps), (std::vector<int>{0, 1}));
}

TEST(PlacementOrder, SideNeighbourHigherUpStillComesFirst) {
  // U sits on W at z=5 and touches the -x face of the tall V on the floor.
  std::vector<Placement> ps = {At(10, 0, 0, 10, 10, 20),  // V
                               At(0, 0, 5, 10, 10, 5),    // U
                               At(0, 0, 0, 10, 10, 5)};   // W
  EXPECT_EQ(PlacementOrder(ps), (std::vector<int>{2, 1, 0}));
}

TEST(PlacementOrder, TouchingOnlyAlongAnEdgeIsNoSideEdge) {
  // A's +x face meets B's -x plane but their z ranges only touch: no dependency, (z,y,x) decides.
  std::vector<Placement> ps = {At(0, 0, 10, 10, 10, 10), At(10, 0, 0, 10, 10, 10),
                               At(0, 0, 0, 10, 10, 10)};
  EXPECT_EQ(PlacementOrder(ps), (std::vector<int>{2, 1, 0}));
}

TEST(PlacementOrder, LowerItemBelowAGapComesFirst) {
  // V hangs over S with a gap. S waits for P (its -x neighbour), P waits for R (high up on T),
  // and R's (z, y, x) comes after V's: only the edge S -> V across the gap keeps V after S.
  std::vector<Placement> ps = {At(11, 0, 10, 4, 5, 2),  // V
                               At(10, 0, 0, 5, 10, 2),  // S
                               At(5, 0, 1, 5, 10, 29),  // P
                               At(5, 0, 0, 5, 10, 1),   // base of P
                               At(0, 5, 10, 5, 5, 5),   // R
                               At(0, 5, 0, 5, 5, 10)};  // T
  std::vector<int> order = PlacementOrder(ps);
  EXPECT_EQ(order, (std::vector<int>{5, 3, 4, 2, 1, 0}));
  EXPECT_TRUE(IsTopDownBuildable(Sequenced(ps, order)));
}

TEST(PlacementOrder, SideEdgeCycleFallsBackToVerticalOrder) {
  // A->B (x contact), B->C (C on B), C->X (X on C), X->A (X's +y face is A's -y face): a cycle.
  std::vector<Placement> ps = {At(1, 0, 1, 1, 2, 1),   // C
                               At(0, 0, 2, 2, 1, 1),   // X
                               At(0, 1, 0, 1, 1, 3),   // A
                               At(1, 1, 0, 1, 1, 1)};  // B
  std::vector<int> order = PlacementOrder(ps);
  // Vertical edges only, ties by (z, y, x): A, B, C, X.
  EXPECT_EQ(order, (std::vector<int>{2, 3, 0, 1}));
  EXPECT_TRUE(IsTopDownBuildable(Sequenced(ps, order)));
}

TEST(IsTopDownBuildable, UpperPlacedFirstFails) {
  std::vector<Placement> ps = {At(0, 0, 0, 10, 10, 10), At(5, 5, 15, 10, 10, 10)};
  ps[0].sequence = 1;
  ps[1].sequence = 0;
  EXPECT_FALSE(IsTopDownBuildable(ps));
  std::swap(ps[0].sequence, ps[1].sequence);
  EXPECT_TRUE(IsTopDownBuildable(ps));
}

TEST(IsTopDownBuildable, SideBySideInAnyOrder) {
  std::vector<Placement> ps = {At(0, 0, 0, 10, 10, 10), At(10, 0, 5, 10, 10, 10)};
  ps[0].sequence = 1;
  ps[1].sequence = 0;
  EXPECT_TRUE(IsTopDownBuildable(ps));
}

// Random non-overlapping boxes; `drop` lets each fall onto what is below (many contacts),
// otherwise they float anywhere (gaps under items).
std::vector<Placement> RandomPlacements(std::mt19937_64& rng, int attempts, bool drop) {
  const Length bin = 24;
  std::uniform_int_distribution<Length> size(1, 8), pos(0, bin - 1);
  std::vector<Placement> ps;
  for (int a = 0; a < attempts; ++a) {
    Placement p = At(pos(rng), pos(rng), pos(rng), size(rng), size(rng), size(rng));
    if (drop) {
      // Snap to even coordinates so faces line up often.
      p.position.x -= p.position.x % 2;
      p.position.y -= p.position.y % 2;
      p.position.z = 0;
      for (const Placement& q : ps) {
        if (FootprintOverlap(BoxAt(p.position, p.size), BoxAt(q.position, q.size)) > 0) {
          p.position.z = std::max(p.position.z, q.position.z + q.size[2]);
        }
      }
    }
    const Box b = BoxAt(p.position, p.size);
    if (b.hi.x > bin || b.hi.y > bin || b.hi.z > bin) continue;
    bool clash = std::any_of(ps.begin(), ps.end(), [&](const Placement& q) {
      return Overlaps(b, BoxAt(q.position, q.size));
    });
    if (!clash) ps.push_back(p);
  }
  return ps;
}

TEST(PlacementOrder, RandomPlacementsAreAlwaysBuildable) {
  std::mt19937_64 rng(20261214);
  for (int round = 0; round < 400; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    std::vector<Placement> ps = RandomPlacements(rng, 150, round % 2 == 0);
    std::vector<int> order = PlacementOrder(ps);
    ASSERT_TRUE(IsPermutation(order, static_cast<int>(ps.size())));
    std::vector<Placement> seq = Sequenced(ps, order);
    ASSERT_TRUE(BruteForceBuildable(seq));
    ASSERT_TRUE(IsTopDownBuildable(seq));
  }
}

TEST(IsTopDownBuildable, AgreesWithBruteForceOnShuffledOrders) {
  std::mt19937_64 rng(7);
  int unbuildable = 0;
  for (int round = 0; round < 300; ++round) {
    std::vector<Placement> ps = RandomPlacements(rng, 40, round % 2 == 0);
    std::vector<int> order(ps.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<Placement> seq = Sequenced(ps, order);
    const bool expected = BruteForceBuildable(seq);
    unbuildable += expected ? 0 : 1;
    ASSERT_EQ(IsTopDownBuildable(seq), expected) << "round " << round;
  }
  EXPECT_GT(unbuildable, 0);
}

// 16 layers of a 25 x 25 grid of touching boxes, odd layers shifted by half a box: 10^4 items
// with many side contacts and four supporters each.
std::vector<Placement> LargeBin() {
  std::vector<Placement> ps;
  Length z = 0;
  for (int layer = 0; layer < 16; ++layer) {
    const Length shift = layer % 2 == 0 ? 0 : 20;
    const Length height = 10 + layer % 3;
    for (int i = 0; i < 25; ++i) {
      for (int j = 0; j < 25; ++j)
        ps.push_back(At(shift + 40 * i, shift + 40 * j, z, 40, 40, height));
    }
    z += height;
  }
  std::mt19937_64 rng(3);
  std::shuffle(ps.begin(), ps.end(), rng);
  return ps;
}

TEST(PlacementOrder, TenThousandItemsQuickly) {
  std::vector<Placement> ps = LargeBin();
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> order = PlacementOrder(ps);
  std::vector<Placement> seq = Sequenced(ps, order);
  const bool buildable = IsTopDownBuildable(seq);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(IsPermutation(order, 10000));
  EXPECT_TRUE(buildable);
#ifdef NDEBUG
  EXPECT_LT(seconds, 1.0);
#else
  EXPECT_LT(seconds, 5.0);  // unoptimised build
#endif
  // Within a layer, the grid's side contacts force x-then-y pushes: the first item is the corner.
  EXPECT_EQ(seq[order[0]].position, (Point{0, 0, 0}));
}

TEST(PlacementOrder, TallStackOfTenThousandQuickly) {
  // One column: every item is above all earlier ones, the worst case for all-pairs methods.
  std::vector<Placement> ps;
  for (int i = 0; i < 10000; ++i) ps.push_back(At(0, 0, 9999 - i, 10, 10, 1));
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> order = PlacementOrder(ps);
  std::vector<Placement> seq = Sequenced(ps, order);
  EXPECT_TRUE(IsTopDownBuildable(seq));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (int k = 0; k < 10000; ++k) ASSERT_EQ(order[k], 9999 - k);
  EXPECT_LT(seconds, 2.0);
  // Swapping two neighbours in the middle of the stack breaks it.
  std::swap(seq[5000].sequence, seq[5001].sequence);
  EXPECT_FALSE(IsTopDownBuildable(seq));
}

}  // namespace
}  // namespace jp
