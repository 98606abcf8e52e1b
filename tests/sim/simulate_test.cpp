// The simulation settings are frozen by these scenes: what must stay put stays within 1 mm and
// 0.5 deg, what must fall, tip or slide moves beyond the "moved" thresholds (10 mm, 5 deg).
#include "sim/simulate.h"

#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace jp::sim {
namespace {

constexpr double kPutMm = 1.0;
constexpr double kPutDeg = 0.5;

// A body from millimetres.
Body Box(double x, double y, double z, double dx, double dy, double dz, double kg) {
  return Body{{x / 1000, y / 1000, z / 1000}, {dx / 1000, dy / 1000, dz / 1000}, kg};
}

Scene Pallet(double friction = 0.5) {
  Scene scene;
  scene.container = {1.2, 0.8, 2.0};
  scene.friction = friction;
  return scene;
}

Report SimulateScene(const Scene& scene, double shake_g) {
  Settings settings;
  settings.shake_g = shake_g;
  Result<Report> report = Simulate(scene, settings);
  EXPECT_TRUE(report.ok()) << report.status().ToString();
  return report.ok() ? *report : Report{};
}

double MaxDisplacement(const std::vector<Motion>& motions) {
  double out = 0;
  for (const Motion& m : motions) out = std::max(out, m.displacement_mm);
  return out;
}

double MaxRotation(const std::vector<Motion>& motions) {
  double out = 0;
  for (const Motion& m : motions) out = std::max(out, m.rotation_deg);
  return out;
}

void ExpectStaysPut(const std::vector<Motion>& motions) {
  ASSERT_FALSE(motions.empty());
  EXPECT_LT(MaxDisplacement(motions), kPutMm);
  EXPECT_LT(MaxRotation(motions), kPutDeg);
}

TEST(SimulateTest, ColumnOfMixedMassesStaysPut) {
  Scene scene = Pallet();
  const double kg[] = {1, 20, 1, 20, 5, 1, 20, 1};  // 20 kg on 1 kg and 1 kg on 20 kg
  double z = 0;
  for (double m : kg) {
    scene.bodies.push_back(Box(400, 250, z, 400, 300, 200, m));
    z += 200;
  }
  const Report report = SimulateScene(scene, 0);
  ExpectStaysPut(report.settle);
  EXPECT_TRUE(report.moved_settle.empty());
  EXPECT_TRUE(report.shake.empty());
  EXPECT_TRUE(report.moved_shake.empty());
  EXPECT_GT(report.simulated_seconds, 0);
}

TEST(SimulateTest, HeavyOnLightColumnOfTenStaysPut) {
  Scene scene = Pallet();
  for (int i = 0; i < 10; ++i) {
    scene.bodies.push_back(Box(300, 200, 150.0 * i, 600, 400, 150, i % 2 ? 20 : 1));
  }
  ExpectStaysPut(SimulateScene(scene, 0).settle);
}

// Three courses on a 1200x800 pallet, two rows deep; the middle course is shifted by half a
// box, so each of its full boxes spans two below (and the half boxes at the ends one).
Scene BrickBond() {
  Scene scene = Pallet();
  const double h = 250;
  int k = 0;
  auto mass = [&k] { return 2.0 + (k++ * 7) % 13; };  // 2 .. 14 kg, mixed
  for (int course = 0; course < 3; ++course) {
    for (int row = 0; row < 2; ++row) {
      const double y = row * 400;
      if (course % 2 == 0) {
        for (int i = 0; i < 3; ++i)
          scene.bodies.push_back(Box(i * 400, y, course * h, 400, 400, h, mass()));
      } else {
        scene.bodies.push_back(Box(0, y, course * h, 200, 400, h, mass()));
        scene.bodies.push_back(Box(200, y, course * h, 400, 400, h, mass()));
        scene.bodies.push_back(Box(600, y, course * h, 400, 400, h, mass()));
        scene.bodies.push_back(Box(1000, y, course * h, 200, 400, h, mass()));
      }
    }
  }
  return scene;
}

TEST(SimulateTest, BrickBondStaysPut) {
  const Report report = SimulateScene(BrickBond(), 0);
  ASSERT_EQ(report.settle.size(), 20u);
  ExpectStaysPut(report.settle);
  EXPECT_TRUE(report.moved_settle.empty());
}

TEST(SimulateTest, BrickBondStaysPutUnderALightShake) {
  const Report report = SimulateScene(BrickBond(), 0.1);
  ExpectStaysPut(report.shake);
  EXPECT_TRUE(report.moved_shake.empty());
}

TEST(SimulateTest, CentreOfMassBeyondTheEdgeFalls) {
  Scene scene = Pallet();
  scene.bodies.push_back(Box(0, 0, 0, 400, 400, 200, 10));
  scene.bodies.push_back(Box(250, 0, 200, 400, 400, 200, 5));  // centre at 450, edge at 400
  const Report report = SimulateScene(scene, 0);
  ASSERT_EQ(report.settle.size(), 2u);
  EXPECT_LT(report.settle[0].displacement_mm, kPutMm);
  EXPECT_TRUE(report.settle[1].displacement_mm > 10 || report.settle[1].rotation_deg > 5);
  EXPECT_EQ(report.moved_settle, std::vector<int>{1});
}

TEST(SimulateTest, OverhangWithCentreOfMassInsideStaysPut) {
  Scene scene = Pallet();
  scene.bodies.push_back(Box(0, 0, 0, 400, 400, 200, 10));
  scene.bodies.push_back(Box(150, 0, 200, 400, 400, 200, 5));  // centre at 350, edge at 400
  ExpectStaysPut(SimulateScene(scene, 0).settle);
}

// On a pallet's deck (x in [0, 1200)) a box overhanging the edge x = 0 falls once its centre is
// beyond it, and stays with its centre inside: the deck's edge acts as a support's edge.
TEST(SimulateTest, PalletDeckEdgeIsASupportEdge) {
  Scene beyond = Pallet();
  beyond.deck = true;
  beyond.bodies.push_back(Box(-250, 0, 0, 400, 400, 200, 10));  // centre at -50
  const Report fell = SimulateScene(beyond, 0);
  EXPECT_EQ(fell.moved_settle, std::vector<int>{0});
  Scene inside = Pallet();
  inside.deck = true;
  inside.bodies.push_back(Box(-150, 0, 0, 400, 400, 200, 10));  // centre at 50
  ExpectStaysPut(SimulateScene(inside, 0).settle);
  beyond.deck = false;  // a floor past the edges holds it
  ExpectStaysPut(SimulateScene(beyond, 0).settle);
}

// The lower box alone is fine (centre at 300 over an edge at 400), not with its load.
TEST(SimulateTest, OverhangingStackFallsWithItsLoad) {
  Scene scene = Pallet();
  scene.bodies.push_back(Box(0, 0, 0, 400, 400, 200, 5));
  scene.bodies.push_back(Box(100, 0, 200, 400, 400, 200, 5));   // centre 300 over edge 400
  scene.bodies.push_back(Box(350, 0, 400, 400, 400, 200, 20));  // together: beyond 400
  const Report report = SimulateScene(scene, 0);
  ASSERT_EQ(report.settle.size(), 3u);
  EXPECT_TRUE(std::find(report.moved_settle.begin(), report.moved_settle.end(), 1) !=
              report.moved_settle.end());
}

TEST(SimulateTest, TallThinBoxTipsUnderAShakeASquatOneDoesNot) {
  // Friction 0.8 > 0.5 g: nothing slides, so only tipping (width/height < 0.5) can move a box.
  Scene scene = Pallet(0.8);
  scene.bodies.push_back(Box(100, 100, 0, 100, 100, 500, 5));  // width / height 0.2
  scene.bodies.push_back(Box(700, 300, 0, 400, 400, 200, 5));  // width / height 2
  const Report report = SimulateScene(scene, 0.5);
  ExpectStaysPut(report.settle);
  ASSERT_EQ(report.shake.size(), 2u);
  EXPECT_TRUE(report.shake[0].displacement_mm > 10 || report.shake[0].rotation_deg > 5);
  EXPECT_LT(report.shake[1].displacement_mm, kPutMm);
  EXPECT_LT(report.shake[1].rotation_deg, kPutDeg);
  EXPECT_EQ(report.moved_shake, std::vector<int>{0});
}

TEST(SimulateTest, BoxSlidesWhenTheShakeExceedsFriction) {
  Scene slippery = Pallet(0.3);
  slippery.bodies.push_back(Box(400, 200, 0, 400, 400, 200, 10));
  const Report slides = SimulateScene(slippery, 0.5);
  ASSERT_EQ(slides.shake.size(), 1u);
  EXPECT_GT(slides.shake[0].displacement_mm, 10);
  EXPECT_LT(slides.shake[0].rotation_deg, kPutDeg);  // slides flat, does not tip
  EXPECT_EQ(slides.moved_shake, std::vector<int>{0});

  Scene grippy = Pallet(0.6);
  grippy.bodies.push_back(Box(400, 200, 0, 400, 400, 200, 10));
  ExpectStaysPut(SimulateScene(grippy, 0.5).shake);
}

TEST(SimulateTest, WallsHoldWhatWouldSlide) {
  Scene tote;
  tote.container = {0.4, 0.4, 0.4};
  tote.friction = 0.1;
  tote.bodies.push_back(Box(0, 0, 0, 400, 400, 200, 10));  // fills the floor
  tote.walls = true;
  ExpectStaysPut(SimulateScene(tote, 0.5).shake);
  tote.walls = false;
  EXPECT_GT(MaxDisplacement(SimulateScene(tote, 0.5).shake), 10);
}

TEST(SimulateTest, SameSceneSameReport) {
  const Scene scene = BrickBond();
  const Report a = SimulateScene(scene, 0.3);
  const Report b = SimulateScene(scene, 0.3);
  ASSERT_EQ(a.settle.size(), b.settle.size());
  ASSERT_EQ(a.shake.size(), b.shake.size());
  for (std::size_t i = 0; i < a.settle.size(); ++i) {
    EXPECT_EQ(a.settle[i].displacement_mm, b.settle[i].displacement_mm);
    EXPECT_EQ(a.settle[i].rotation_deg, b.settle[i].rotation_deg);
    EXPECT_EQ(a.shake[i].displacement_mm, b.shake[i].displacement_mm);
    EXPECT_EQ(a.shake[i].rotation_deg, b.shake[i].rotation_deg);
  }
  EXPECT_EQ(a.moved_shake, b.moved_shake);
  EXPECT_EQ(a.simulated_seconds, b.simulated_seconds);
}

// The service's workers simulate side by side: each world is its own.
TEST(SimulateTest, ConcurrentScenesGiveTheSerialReports) {
  const Scene scene = BrickBond();
  const Report serial = SimulateScene(scene, 0.2);
  Report a, b;
  std::thread first([&] { a = SimulateScene(scene, 0.2); });
  std::thread second([&] { b = SimulateScene(scene, 0.2); });
  first.join();
  second.join();
  ASSERT_EQ(a.shake.size(), serial.shake.size());
  ASSERT_EQ(b.shake.size(), serial.shake.size());
  for (std::size_t i = 0; i < serial.shake.size(); ++i) {
    EXPECT_EQ(a.shake[i].displacement_mm, serial.shake[i].displacement_mm);
    EXPECT_EQ(b.shake[i].displacement_mm, serial.shake[i].displacement_mm);
  }
}

TEST(SimulateTest, EmptySceneIsNothingToReport) {
  const Report report = SimulateScene(Pallet(), 0.2);
  EXPECT_TRUE(report.settle.empty());
  EXPECT_TRUE(report.shake.empty());
  EXPECT_TRUE(report.moved_settle.empty());
}

TEST(SimulateTest, RejectsWhatItCannotSimulate) {
  Settings settings;
  Scene too_many = Pallet();
  too_many.bodies.assign(kMaxBodies + 1, Box(0, 0, 0, 100, 100, 100, 1));
  EXPECT_EQ(Simulate(too_many, settings).status().code(), StatusCode::kInvalidArgument);

  Scene flat = Pallet();
  flat.bodies.push_back(Box(0, 0, 0, 100, 0, 100, 1));
  EXPECT_EQ(Simulate(flat, settings).status().code(), StatusCode::kInvalidArgument);

  Scene weightless = Pallet();
  weightless.bodies.push_back(Box(0, 0, 0, 100, 100, 100, 0));
  EXPECT_EQ(Simulate(weightless, settings).status().code(), StatusCode::kInvalidArgument);

  Scene frictionless = Pallet(0);
  EXPECT_EQ(Simulate(frictionless, settings).status().code(), StatusCode::kInvalidArgument);

  for (double g : {-0.1, 1.5}) {
    Settings shaky;
    shaky.shake_g = g;
    EXPECT_EQ(Simulate(Pallet(), shaky).status().code(), StatusCode::kInvalidArgument) << g;
  }
}

// A full pallet of 200 cartons (5 layers of 8 x 5 columns, mixed masses): nothing moves
// settle-only. The wall time is printed for docs/stability.md, not asserted.
TEST(SimulateTest, TwoHundredCartonPalletStaysPut) {
  Scene scene = Pallet();
  int k = 0;
  for (int layer = 0; layer < 5; ++layer) {
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 5; ++j) {
        scene.bodies.push_back(
            Box(i * 150, j * 160, layer * 200, 150, 160, 200, 1 + (k++ * 5) % 19));
      }
    }
  }
  const Report report = SimulateScene(scene, 0);
  EXPECT_TRUE(report.moved_settle.empty());
  EXPECT_LT(MaxDisplacement(report.settle), 2 * kPutMm);
  EXPECT_LT(MaxRotation(report.settle), kPutDeg);
  std::printf("200 cartons: %.1f s simulated in %.2f s wall, max settle %.3f mm %.3f deg\n",
              report.simulated_seconds, report.wall_seconds, MaxDisplacement(report.settle),
              MaxRotation(report.settle));
}

}  // namespace
}  // namespace jp::sim
