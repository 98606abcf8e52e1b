#include "executor/simulation/placement_error.h"

#include <cmath>

#include <gtest/gtest.h>

namespace jp::exec {
namespace {

TEST(PlacementErrorSimulator, WithoutNoiseItIsTheBiasPlusTheDrift) {
  ErrorModel m;
  m.sigma_x = m.sigma_y = m.sigma_yaw = 0;
  m.bias_x = 0.004;
  m.bias_y = -0.002;
  m.bias_yaw = 0.01;
  m.drift_x = 0.0001;
  PlacementErrorSimulator arm(m, 1);
  for (int i = 0; i < 5; ++i) {
    const BoxPose p = arm.Place(BoxPose{1, 2, 0.3, 0.5});
    EXPECT_NEAR(p.x, 1 + 0.004 + 0.0001 * i, 1e-15);
    EXPECT_NEAR(p.y, 2 - 0.002, 1e-15);
    EXPECT_DOUBLE_EQ(p.z, 0.3);  // no error along z (the paper ignores it)
    EXPECT_NEAR(p.yaw, 0.51, 1e-15);
  }
  EXPECT_EQ(arm.placements(), 5);
}

TEST(PlacementErrorSimulator, GaussianAroundTheBias) {
  const ErrorModel m;  // the headline model
  PlacementErrorSimulator arm(m, 42);
  constexpr int kDraws = 20000;
  double sum_x = 0, sum_y = 0, sum_yaw = 0, sq_y = 0;
  for (int i = 0; i < kDraws; ++i) {
    const BoxPose p = arm.Place(BoxPose{});
    sum_x += p.x - m.drift_x * i;
    sum_y += p.y;
    sq_y += p.y * p.y;
    sum_yaw += p.yaw;
  }
  EXPECT_NEAR(sum_x / kDraws, m.bias_x, 0.0001);
  EXPECT_NEAR(sum_y / kDraws, m.bias_y, 0.0001);
  EXPECT_NEAR(sum_yaw / kDraws, m.bias_yaw, 0.001);
  const double mean_y = sum_y / kDraws;
  EXPECT_NEAR(std::sqrt(sq_y / kDraws - mean_y * mean_y), m.sigma_y, 0.0001);
}

TEST(PlacementErrorSimulator, DeterministicBySeed) {
  const ErrorModel m;
  PlacementErrorSimulator a(m, 9), b(m, 9), c(m, 10);
  bool differs = false;
  for (int i = 0; i < 10; ++i) {
    const BoxPose pa = a.Place(BoxPose{}), pb = b.Place(BoxPose{}), pc = c.Place(BoxPose{});
    EXPECT_EQ(pa.x, pb.x);
    EXPECT_EQ(pa.y, pb.y);
    EXPECT_EQ(pa.yaw, pb.yaw);
    differs = differs || pa.x != pc.x;
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace jp::exec
