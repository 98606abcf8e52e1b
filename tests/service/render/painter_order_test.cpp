#include "service/render/painter_order.h"

#include <gtest/gtest.h>

#include <random>

namespace jp::render {
namespace {

Cuboid Box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {{x0, y0, z0}, {x1, y1, z1}};
}

double Volume(const Cuboid& c) {
  return (c.hi[0] - c.lo[0]) * (c.hi[1] - c.lo[1]) * (c.hi[2] - c.lo[2]);
}

// No piece drawn earlier is in front of one drawn later: the order is a correct painter's order.
void ExpectPaintable(const std::vector<PaintPiece>& order) {
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      ASSERT_NE(FrontOf(order[i].piece, order[j].piece), 1)
          << "piece " << i << " (box " << order[i].box << ") is in front of piece " << j << " (box "
          << order[j].box << ") but drawn first";
    }
  }
}

// Every box is drawn, as itself or as pieces that fill it.
void ExpectCovers(const std::vector<Cuboid>& boxes, const std::vector<PaintPiece>& order) {
  std::vector<double> volume(boxes.size(), 0);
  for (const PaintPiece& p : order) volume.at(p.box) += Volume(p.piece);
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    EXPECT_NEAR(volume[b], Volume(boxes[b]), 1e-9 * Volume(boxes[b])) << "box " << b;
  }
}

std::size_t Position(const std::vector<PaintPiece>& order, int box) {
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (order[i].box == box) return i;
  }
  return order.size();
}

TEST(FrontOf, OnTopInFrontAndBesideApart) {
  const Cuboid floor = Box(0, 0, 0, 2, 2, 1);
  EXPECT_EQ(FrontOf(Box(0, 0, 1, 2, 2, 2), floor), 1);  // resting on it
  EXPECT_EQ(FrontOf(floor, Box(0, 0, 1, 2, 2, 2)), -1);
  EXPECT_EQ(FrontOf(Box(0, 2, 0, 2, 4, 1), floor), 1);  // in front (+y)
  EXPECT_EQ(FrontOf(Box(2, 0, 0, 4, 2, 1), floor), 1);  // right of it (+x)
  // Diagonal neighbours (+x, -y): their projections only touch.
  EXPECT_EQ(FrontOf(Box(2, -2, 0, 4, 0, 1), floor), 0);
  // Far apart.
  EXPECT_EQ(FrontOf(Box(10, -10, 0, 11, -9, 1), floor), 0);
}

// A long box in front of a short one at its far end: the short box's far corner (x+y+z of its
// low corner) is the larger, so that key would draw the long box first and hide nothing of
// the short one that it should hide.
TEST(PaintOrder, LongBoxInFrontBeatsTheFarCornerKey) {
  const Cuboid short_box = Box(9, 0, 0, 10, 1, 1);  // key 9
  const Cuboid long_box = Box(0, 1, 0, 10, 2, 1);   // key 1, in front (+y)
  ASSERT_EQ(FrontOf(long_box, short_box), 1);
  ASSERT_LT(long_box.lo[0] + long_box.lo[1] + long_box.lo[2],
            short_box.lo[0] + short_box.lo[1] + short_box.lo[2]);
  const std::vector<Cuboid> boxes = {long_box, short_box};
  const std::vector<PaintPiece> order = PaintOrder(boxes);
  ASSERT_EQ(order.size(), 2u);
  EXPECT_LT(Position(order, 1), Position(order, 0));
  ExpectPaintable(order);
}

// The near-corner key (x+y+z of the high corner) fails the other way: a small box resting on
// the left end of a long one has the smaller key but is in front.
TEST(PaintOrder, SmallBoxOnALongOneBeatsTheNearCornerKey) {
  const Cuboid long_box = Box(0, 0, 0, 10, 1, 1);  // near key 12
  const Cuboid small_box = Box(0, 0, 1, 1, 1, 2);  // near key 4, on top of its left end
  ASSERT_EQ(FrontOf(small_box, long_box), 1);
  const std::vector<Cuboid> boxes = {small_box, long_box};
  const std::vector<PaintPiece> order = PaintOrder(boxes);
  EXPECT_LT(Position(order, 1), Position(order, 0));
  ExpectPaintable(order);
}

// Three rods along x, y and z, each in front of the next: no order of whole boxes is right, so
// the cycle is cut into pieces that can be ordered.
TEST(PaintOrder, CutsACycleOfThreeRods) {
  const std::vector<Cuboid> boxes = {Box(2, 0, 0, 3, 3, 1), Box(0, 2, 0, 2, 3, 3),
                                     Box(0, 1, 1, 3, 2, 2)};
  ASSERT_EQ(FrontOf(boxes[0], boxes[1]), 1);
  ASSERT_EQ(FrontOf(boxes[1], boxes[2]), 1);
  ASSERT_EQ(FrontOf(boxes[2], boxes[0]), 1);
  const std::vector<PaintPiece> order = PaintOrder(boxes);
  EXPECT_GT(order.size(), boxes.size());
  ExpectPaintable(order);
  ExpectCovers(boxes, order);
}

TEST(PaintOrder, EmptyAndSingle) {
  EXPECT_TRUE(PaintOrder({}).empty());
  EXPECT_EQ(PaintOrder({Box(0, 0, 0, 1, 1, 1)}).size(), 1u);
}

// Random disjoint boxes of mixed, long shapes (rejection sampling in a 20³ region, integer
// corners, so that many touch): every pair drawn in a consistent order.
TEST(PaintOrder, RandomDisjointBoxesArePaintable) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Cuboid> boxes;
    std::uniform_int_distribution<int> corner(0, 19), extent(1, 8);
    for (int attempt = 0; attempt < 2000 && boxes.size() < 150; ++attempt) {
      const double x = corner(rng), y = corner(rng), z = corner(rng);
      const Cuboid c = Box(x, y, z, x + extent(rng), y + extent(rng), z + extent(rng));
      bool free = true;
      for (const Cuboid& o : boxes) {
        free = free && !(c.lo[0] < o.hi[0] && o.lo[0] < c.hi[0] && c.lo[1] < o.hi[1] &&
                         o.lo[1] < c.hi[1] && c.lo[2] < o.hi[2] && o.lo[2] < c.hi[2]);
      }
      if (free) boxes.push_back(c);
    }
    const std::vector<PaintPiece> order = PaintOrder(boxes);
    ExpectPaintable(order);
    ExpectCovers(boxes, order);
  }
}

}  // namespace
}  // namespace jp::render
