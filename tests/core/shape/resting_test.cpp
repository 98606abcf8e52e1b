#include "core/shape/resting.h"

#include <gtest/gtest.h>

#include <cmath>

namespace jp {
namespace {

std::vector<Vec3> Corners(double x, double y, double z) {
  std::vector<Vec3> out;
  for (int k = 0; k < 8; ++k) out.emplace_back(k & 1 ? x : -x, k & 2 ? y : -y, k & 4 ? z : -z);
  return out;
}

TEST(RestingFaces, ABoxHasSixFacesBiggestMostProbable) {
  const std::vector<RestingFace> faces = RestingFaces(Corners(3, 2, 1), Vec3::Zero());
  ASSERT_EQ(faces.size(), 6u);
  double sum = 0;
  for (const RestingFace& f : faces) sum += f.probability;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // The 6 x 4 faces (normal +-z) first, the 4 x 2 faces (normal +-x) last, in pairs.
  EXPECT_NEAR(std::abs(faces[0].normal.z()), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(faces[1].normal.z()), 1.0, 1e-12);
  EXPECT_NEAR(faces[0].probability, faces[1].probability, 1e-12);
  EXPECT_NEAR(std::abs(faces[5].normal.x()), 1.0, 1e-12);
  EXPECT_GT(faces[1].probability, faces[2].probability);
}

TEST(RestingFaces, ACubeRestsOnEachFaceOneTimeInSix) {
  for (const RestingFace& f : RestingFaces(Corners(1, 1, 1), Vec3::Zero())) {
    EXPECT_NEAR(f.probability, 1.0 / 6, 1e-12);
  }
}

TEST(RestingFaces, ALeaningPrismCannotRestOnItsTopOrBottom) {
  // A unit square at z = 0 and its copy shifted 3 along x at z = 1: the centre of mass
  // (2, 0.5, 0.5) projects outside both squares, so it rolls off them onto a side.
  std::vector<Vec3> pts;
  for (int k = 0; k < 4; ++k) {
    pts.emplace_back(k & 1, (k >> 1) & 1, 0);
    pts.emplace_back(3 + (k & 1), (k >> 1) & 1, 1);
  }
  const std::vector<RestingFace> faces = RestingFaces(pts, Vec3(2, 0.5, 0.5));
  EXPECT_EQ(faces.size(), 4u);
  double sum = 0;
  for (const RestingFace& f : faces) {
    sum += f.probability;
    EXPECT_LT(std::abs(f.normal.z()), 0.999);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(RestingFaces, CylinderCapsSubtendTheirDiscs) {
  const double r = 20, h = 40;
  const ShapeSource s = PrimitiveSource({PrimitiveKind::kCylinder, r, h});
  const std::vector<RestingFace> faces = RestingFaces(s.hull_points, Vec3(0, 0, h / 2));
  // A disc of radius r at distance h/2: solid angle 2 pi (1 - cos t), probability (1 - cos t)/2.
  const double cap = (1 - (h / 2) / std::hypot(h / 2, r)) / 2;
  int caps = 0;
  double sides = 0;
  for (const RestingFace& f : faces) {
    if (std::abs(f.normal.z()) > 0.999) {
      ++caps;
      EXPECT_NEAR(f.probability, cap, 0.01 * cap);
    } else {
      sides += f.probability;
    }
  }
  EXPECT_EQ(caps, 2);
  EXPECT_NEAR(sides, 1 - 2 * cap, 0.01);
  EXPECT_EQ(faces.size(), 2u + 64u);  // the 64 side facets of the hull sample
}

}  // namespace
}  // namespace jp
