// Quasi-static resting poses (thesis 002, Appendix B-2, after Goldberg et al. 1999): the item
// rests on a face of its convex hull; the chance of a face is the solid angle it subtends from
// the centre of mass over 4 pi. A face is stable when the centre of mass projects inside it;
// the share of the unstable faces (which roll on to a neighbour) is spread over the stable ones
// in proportion (a simplification of Goldberg's rolling graph). Coplanar hull triangles are one
// face. CGAL's convex_hull_3 builds the hull (resting.cpp only).
#pragma once

#include <vector>

#include "core/shape/voxelize.h"

namespace jp {

struct RestingFace {
  Vec3 normal;  // outward unit normal in the points' frame
  double probability = 0;
};

// The stable faces, most probable first; probabilities sum to 1 (empty for degenerate input).
std::vector<RestingFace> RestingFaces(const std::vector<Vec3>& points, const Vec3& centre);

}  // namespace jp
