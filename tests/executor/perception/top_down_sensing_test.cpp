#include "executor/perception/top_down_sensing.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace jp::exec {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kPixel = 0.001;

double YawError(double a, double b) { return std::remainder(a - b, std::numbers::pi); }

// Random boxes with random poses, each with neighbours: a grid of three by three boxes of the
// same height, the sensed one in the middle, turned by a small yaw half of the time; its
// neighbours touch it (edge to edge, or at its corners when it is turned) and each other.
void SenseGrids(double pixel) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> side(0.15, 0.5), height(0.1, 0.4), shift(-0.03, 0.03),
      yaw(-4 * kDeg, 4 * kDeg), unit(0, 1);
  TopDownCamera camera;
  camera.pixel = pixel;
  double worst_xy = 0, worst_yaw = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double dx = side(rng), dy = side(rng), dz = height(rng);
    const double base_z = unit(rng) < 0.5 ? 0 : 0.2;
    const double turn = trial % 2 == 0 ? 0 : yaw(rng);
    const double c = std::cos(turn), s = std::abs(std::sin(turn));
    const double hx = (c * dx + s * dy) / 2, hy = (s * dx + c * dy) / 2;  // its hull
    const double cx = 0.1 + 1.5 * dx + shift(rng), cy = 0.1 + 1.5 * dy + shift(rng);
    Scene scene;
    scene.bin_size = {3 * dx + 0.3, 3 * dy + 0.3, 1.5};
    int centre = -1;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        SceneBox box;
        box.size = {dx, dy, dz};
        box.pose = {cx + i * (hx + dx / 2), cy + j * (hy + dy / 2), base_z, 0};
        if (i == 0 && j == 0) {
          centre = static_cast<int>(scene.placed.size());
          box.pose.yaw = turn;
        }
        scene.placed.push_back(box);
      }
    }
    const SceneBox& truth = scene.placed[centre];
    BoxPose expected = truth.pose;
    expected.x += shift(rng);
    expected.y += shift(rng);
    expected.yaw = 0;
    const Result<BoxPose> sensed = SenseBox(scene, centre, expected, camera, trial);
    ASSERT_TRUE(sensed.ok()) << trial << ": " << sensed.status().message();
    EXPECT_NEAR(sensed->x, truth.pose.x, pixel) << trial << ", yaw " << turn / kDeg;
    worst_xy = std::max(
        {worst_xy, std::abs(sensed->x - truth.pose.x), std::abs(sensed->y - truth.pose.y)});
    worst_yaw = std::max(worst_yaw, std::abs(YawError(sensed->yaw, truth.pose.yaw)));
    EXPECT_NEAR(sensed->z, base_z, 0.001);
  }
  std::printf("%.0f mm/px: worst %.3f mm, %.3f deg\n", pixel * 1000, worst_xy * 1000,
              worst_yaw / kDeg);
  EXPECT_LT(worst_xy, 1.0 * pixel);
  EXPECT_LT(worst_yaw, 0.5 * kDeg);
}

TEST(SenseBox, SmallErrorOverRandomPosesWithTouchingNeighbours) { SenseGrids(kPixel); }
// The FRM benchmark's camera: 2 mm per pixel (about 1.3 Mpx over the 2.2 m x 1.2 m container).
TEST(SenseBox, SmallErrorAtTwoMillimetresPerPixel) { SenseGrids(2 * kPixel); }

// A lone box, rotated anywhere in a quarter turn either side of what was expected: the sensed
// yaw is the truth (not its quarter-turn alias), also across OpenCV's angle convention.
TEST(SenseBox, RotatedBoxesKeepTheirYaw) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> yaw(-40 * kDeg, 40 * kDeg), base(-3.2, 3.2),
      side(0.15, 0.45);
  TopDownCamera camera;
  for (int trial = 0; trial < 40; ++trial) {
    Scene scene;
    scene.bin_size = {1.2, 1.0, 1};
    const double dx = side(rng), dy = dx * (trial % 2 == 0 ? 0.6 : 1.4);
    const double expected_yaw = base(rng);
    SceneBox box{{dx, dy, 0.2}, {0.6, 0.5, 0.1, expected_yaw + yaw(rng)}};
    scene.placed.push_back(box);
    const BoxPose expected{0.6, 0.5, 0.1, expected_yaw};
    const Result<BoxPose> sensed = SenseBox(scene, 0, expected, camera, trial);
    ASSERT_TRUE(sensed.ok()) << trial;
    EXPECT_NEAR(YawError(sensed->yaw, box.pose.yaw), 0, 0.5 * kDeg) << trial;
    // Reported near the expected yaw (not a half turn away), so errors read as small angles.
    EXPECT_LT(std::abs(sensed->yaw - expected_yaw), std::numbers::pi / 2) << trial;
    EXPECT_NEAR(sensed->x, 0.6, kPixel);
    EXPECT_NEAR(sensed->y, 0.5, kPixel);
  }
}

// OpenCV >= 4.5.1 gives a box turned by -3 deg as 87 deg with width and height swapped.
TEST(SenseBox, SmallNegativeYawIsNotAQuarterTurn) {
  Scene scene;
  scene.bin_size = {1, 1, 1};
  scene.placed.push_back({{0.4, 0.25, 0.3}, {0.5, 0.5, 0, -3 * kDeg}});
  const Result<BoxPose> sensed = SenseBox(scene, 0, BoxPose{0.5, 0.5, 0, 0}, TopDownCamera{}, 3);
  ASSERT_TRUE(sensed.ok());
  EXPECT_NEAR(sensed->yaw, -3 * kDeg, 0.3 * kDeg);
}

TEST(SenseBox, PicksTheBlobNearTheExpectedPoseAtTheExpectedHeight) {
  Scene scene;
  scene.bin_size = {1.2, 0.8, 1};
  // A taller and a lower box around the one sensed, which stands on the lower one.
  scene.placed.push_back({{0.3, 0.3, 0.2}, {0.3, 0.3, 0, 0}});
  scene.placed.push_back({{0.3, 0.3, 0.4}, {0.62, 0.3, 0, 0}});
  scene.placed.push_back({{0.2, 0.2, 0.1}, {0.31, 0.3, 0.2, 2 * kDeg}});
  const Result<BoxPose> sensed = SenseBox(scene, 2, BoxPose{0.3, 0.3, 0.2, 0}, TopDownCamera{}, 1);
  ASSERT_TRUE(sensed.ok()) << sensed.status().message();
  EXPECT_NEAR(sensed->x, 0.31, kPixel);
  EXPECT_NEAR(sensed->y, 0.3, kPixel);
  EXPECT_NEAR(sensed->z, 0.2, 0.001);
  EXPECT_NEAR(sensed->yaw, 2 * kDeg, 0.5 * kDeg);
}

TEST(SenseBox, NotFoundWhenTheBoxIsNotWhereExpected) {
  Scene scene;
  scene.bin_size = {1.2, 0.8, 1};
  scene.placed.push_back({{0.2, 0.2, 0.2}, {1.5, 0.3, 0, 0}});  // fell off the bin
  const Result<BoxPose> sensed = SenseBox(scene, 0, BoxPose{0.3, 0.3, 0, 0}, TopDownCamera{}, 1);
  ASSERT_FALSE(sensed.ok());
  EXPECT_EQ(sensed.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(SenseBox(scene, 1, BoxPose{}, TopDownCamera{}, 1).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(SenseBox, DeterministicBySeed) {
  Scene scene;
  scene.bin_size = {1, 1, 1};
  scene.placed.push_back({{0.3, 0.2, 0.2}, {0.5, 0.5, 0, 0.01}});
  TopDownCamera noisy;
  noisy.depth_noise = 0.002;
  const BoxPose e{0.5, 0.5, 0, 0};
  const Result<BoxPose> a = SenseBox(scene, 0, e, noisy, 4), b = SenseBox(scene, 0, e, noisy, 4);
  const Result<BoxPose> c = SenseBox(scene, 0, e, noisy, 5);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->x, b->x);
  EXPECT_EQ(a->z, b->z);
  EXPECT_NE(a->z, c->z);
}

}  // namespace
}  // namespace jp::exec
