#include "executor/kinematics/opw.h"

#include <cmath>

#include <gtest/gtest.h>

namespace jp::exec {
namespace {

// At the paper's zero angles the arm stands straight up: the flange is at
// (a1 + a2, b, c1 + c2 + c3 + c4) with the base's orientation.
TEST(Opw, ForwardAtPaperZeroIsTheUprightArm) {
  OpwParams p{0.35, 0.041, 0, 0.675, 1.15, 1.0, 0.215, {}, {1, 1, 1, 1, 1, 1}};
  const Eigen::Isometry3d f = ForwardKinematics(p, Joints{});
  EXPECT_NEAR(f.translation().x(), 0.391, 1e-12);
  EXPECT_NEAR(f.translation().y(), 0, 1e-12);
  EXPECT_NEAR(f.translation().z(), 0.675 + 1.15 + 1.0 + 0.215, 1e-12);
  EXPECT_TRUE(f.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

}  // namespace
}  // namespace jp::exec
