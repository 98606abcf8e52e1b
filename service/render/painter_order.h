// Painter's order for axis-aligned boxes seen along (-1, -1, -1) (from +x, +y, +z): an order in
// which every box comes after every box it may hide, so drawing them in turn is correct.
//
// Why not a key: sorting by x+y+z of a corner is wrong for long boxes (a long box lying behind a
// short one can have the larger key). The order here is a topological order of the "in front
// of" relation, exact for disjoint boxes: A is in front of B when their projections' interiors
// overlap and a view ray through the overlap meets B first. With D = A - B (the Minkowski
// difference, a box), the line t·(1,1,1) crosses D's interior iff max_i D.lo[i] < min_i D.hi[i],
// and A is in front iff that t interval is positive.
//
// The relation can have cycles even for disjoint boxes (three rods along x, y and z, each
// resting on the next), which no order of whole boxes draws right. A strongly connected
// component of it is cut along every face plane of its members: the pieces then have, on each
// axis, equal or disjoint intervals, so a piece in front of another is on its + side along
// every axis where they differ, and the sum of the intervals' ranks orders them: no cycle.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace jp::render {

struct Cuboid {
  std::array<double, 3> lo{}, hi{};
};

// +1: a is in front of b (draw a later); -1: b is in front of a; 0: their projections' interiors
// do not overlap (either order). Touching is not overlap (relative tolerance 1e-9).
int FrontOf(const Cuboid& a, const Cuboid& b);

struct PaintPiece {
  int box = 0;   // index into the input
  Cuboid piece;  // the whole box, or a piece of it when a cycle was cut
};

// A component of a cycle is cut into at most this many pieces; a larger one (never seen in
// plans) is drawn in the order of its corners' x+y+z, which may show a wrong overlap there.
inline constexpr std::size_t kMaxCyclePieces = 20'000;

// Every box, or its pieces, in an order to draw them in. Cost: the pairs whose projected
// bounding rectangles share a cell of a screen grid (about n times the boxes along a view ray).
std::vector<PaintPiece> PaintOrder(const std::vector<Cuboid>& boxes);

}  // namespace jp::render
