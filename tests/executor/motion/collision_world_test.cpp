#include "executor/motion/collision_world.h"

#include <gtest/gtest.h>

#include "executor/kinematics/opw.h"
#include "tests/executor/motion/test_cell.h"

namespace jp::exec {
namespace {

using testing::MotionTestCell;

Eigen::Vector3d FacePoint(const Cell& cell, const Joints& q) {
  return (cell.base * ForwardKinematics(cell.kinematics, q) * cell.tool).translation();
}

Scene PalletScene() {
  Scene s;
  s.bin_size = {1.2, 0.8, 1.5};
  return s;
}

TEST(CollisionWorld, HomeIsFreeAndABoxAroundTheToolIsNot) {
  const Cell cell = MotionTestCell();
  Scene scene = PalletScene();
  const std::array<double, 3> box{0.4, 0.3, 0.25};
  {
    CollisionWorld world(cell, scene, box, std::nullopt, BoxPose{0.2, 0.15, 0, 0}, 0.02);
    EXPECT_EQ(world.Collision(cell.home, {}), std::nullopt);
  }
  // A placed box (bin frame) whose volume holds the cup face at home.
  const Eigen::Vector3d face = cell.bin.inverse() * FacePoint(cell, cell.home);
  scene.placed.push_back({{0.3, 0.3, 0.3}, {face.x(), face.y(), face.z() - 0.15, 0}});
  CollisionWorld world(cell, scene, box, std::nullopt, BoxPose{0.2, 0.15, 0, 0}, 0.02);
  const auto hit = world.Collision(cell.home, {});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NE(hit->find("placed box 0"), std::string::npos) << *hit;
  // The highest obstacle is that box's top.
  EXPECT_NEAR(world.BinTop(), (cell.bin * Eigen::Vector3d(0, 0, face.z() + 0.15)).z(), 1e-9);
}

// The carried box hangs under the cup face: a configuration that puts the face at a box's
// height above the deck, box base exactly on the deck top, is free at the place stage (the
// support is not tested), and with the 1 mm clearance even when the support is tested; a face
// 5 mm lower pushes the box into the deck.
TEST(CollisionWorld, ExactContactIsNotACollision) {
  Cell cell = MotionTestCell();
  const Joints q = cell.home;
  const Eigen::Vector3d face = FacePoint(cell, q);  // world
  const std::array<double, 3> box{0.3, 0.3, 0.2};
  // Put the bin frame so the deck top is exactly at the carried box's base.
  auto with_deck_at = [&](double base_z) {
    Cell c = cell;
    c.bin.translation() = Eigen::Vector3d(face.x() - 0.6, face.y() - 0.4, base_z);
    return c;
  };
  // The home pose's cup points along the flange axis; use its actual z extent via the box.
  const Eigen::Isometry3d face_pose = cell.base * ForwardKinematics(cell.kinematics, q) * cell.tool;
  // The lowest corner of the carried box (its frame follows the cup face).
  double lowest = 1e9;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(c & 1 ? 0.15 : -0.15, c & 2 ? 0.15 : -0.15, c & 4 ? 0.2 : 0.0);
    lowest = std::min(lowest, (face_pose * corner).z());
  }
  const CollisionContext placing{.carrying = true, .place_stage = true, .padded = false};
  const CollisionContext carrying{.carrying = true, .padded = false};
  {
    const Cell c = with_deck_at(lowest);
    const Eigen::Vector3d base_in_bin =
        c.bin.inverse() * Eigen::Vector3d(face.x(), face.y(), lowest);
    CollisionWorld world(c, PalletScene(), box, std::nullopt,
                         BoxPose{base_in_bin.x(), base_in_bin.y(), 0, 0}, 0.02);
    EXPECT_EQ(world.Collision(q, placing), std::nullopt);
    EXPECT_EQ(world.Collision(q, carrying), std::nullopt);
  }
  {
    const Cell c = with_deck_at(lowest + 0.005);
    CollisionWorld world(c, PalletScene(), box, std::nullopt, BoxPose{0.6, 0.4, 0.005, 0}, 0.02);
    const auto hit = world.Collision(q, carrying);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NE(hit->find("carried box vs pallet deck"), std::string::npos) << *hit;
  }
}

TEST(CollisionWorld, EdgeCheckFindsAnObstacleBetweenFreeEnds) {
  const Cell cell = MotionTestCell();
  const double deg = M_PI / 180;
  Joints a = cell.home, b = cell.home;
  a[0] = -40 * deg;
  b[0] = 40 * deg;
  // A tall box where the cup passes at joint 1 = 0 (home).
  const Eigen::Vector3d face = cell.bin.inverse() * FacePoint(cell, cell.home);
  Scene scene = PalletScene();
  scene.placed.push_back({{0.2, 0.2, 2.0}, {face.x(), face.y(), -0.15, 0}});
  CollisionWorld world(cell, scene, {0.3, 0.3, 0.2}, std::nullopt, BoxPose{}, 0.02);
  ASSERT_EQ(world.Collision(a, {}), std::nullopt);
  ASSERT_EQ(world.Collision(b, {}), std::nullopt);
  EXPECT_TRUE(world.EdgeCollision(a, b, 0.02, {}).has_value());
  Joints c = a;
  c[0] = -30 * deg;
  EXPECT_EQ(world.EdgeCollision(a, c, 0.02, {}), std::nullopt);
}

}  // namespace
}  // namespace jp::exec
