#include "core/stability/equilibrium.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace jp {
namespace {

StackBody Body(Length x, Length y, Length z, Length dx, Length dy, Length dz, double mass = 1) {
  return {BoxAt({x, y, z}, {dx, dy, dz}), mass};
}

EquilibriumSettings Settings(double lateral_g = 0, bool walls = false,
                             Dims bin = {1000, 1000, 1000}) {
  EquilibriumSettings s;
  s.friction = 0.5;
  s.lateral_g = lateral_g;
  s.walls = walls;
  s.bin = bin;
  return s;
}

TEST(StackInEquilibrium, EmptyStackIsInEquilibrium) {
  EXPECT_TRUE(StackInEquilibrium({}, Settings(), nullptr));
}

TEST(StackInEquilibrium, BoxOnTheFloor) {
  EXPECT_TRUE(StackInEquilibrium({Body(0, 0, 0, 10, 10, 10)}, Settings(), nullptr));
}

TEST(StackInEquilibrium, FloatingBoxIsNot) {
  EXPECT_FALSE(StackInEquilibrium({Body(0, 0, 5, 10, 10, 10)}, Settings(), nullptr));
}

// Thesis §2-2-4: a box whose centre of mass lies beyond its support's edge tips.
TEST(StackInEquilibrium, CentreOfMassBeyondTheSupportEdgeTips) {
  const StackBody lower = Body(0, 0, 0, 10, 10, 10);
  // Upper 10 wide at x = 6: centre at 11, the support ends at 10.
  EXPECT_FALSE(StackInEquilibrium({lower, Body(6, 0, 10, 10, 10, 10)}, Settings(), nullptr));
  // At x = 4 its centre (9) is over the support.
  EXPECT_TRUE(StackInEquilibrium({lower, Body(4, 0, 10, 10, 10, 10)}, Settings(), nullptr));
  // Exactly at the edge (centre 10): the limit, still balanced (all force at the edge).
  EXPECT_TRUE(StackInEquilibrium({lower, Body(5, 0, 10, 10, 10, 10)}, Settings(), nullptr));
}

// A bridge over two boxes with a gap between them: neither alone holds it, both do.
TEST(StackInEquilibrium, BridgeOverTwoBoxes) {
  const std::vector<StackBody> stack{Body(0, 0, 0, 10, 10, 10), Body(20, 0, 0, 10, 10, 10),
                                     Body(5, 0, 10, 20, 10, 5)};
  EXPECT_TRUE(StackInEquilibrium(stack, Settings(), nullptr));
  // Without the right pier, the bridge's centre (15) is beyond the left one's edge (10).
  EXPECT_FALSE(StackInEquilibrium({stack[0], stack[2]}, Settings(), nullptr));
}

// Load path: the lower box overhangs but is fine alone; the box on its overhanging end tips it.
TEST(StackInEquilibrium, OverhangFineAloneButNotWithItsLoad) {
  const StackBody base = Body(0, 0, 0, 10, 10, 10);
  const StackBody middle = Body(3, 0, 10, 10, 10, 10);  // centre 8 over [0, 10]
  const StackBody top = Body(9, 0, 20, 4, 10, 10, 2);   // centre 11, on middle's [9, 13]
  EXPECT_TRUE(StackInEquilibrium({base, middle}, Settings(), nullptr));
  // The top alone on a fully supported middle is fine.
  EXPECT_TRUE(StackInEquilibrium({Body(3, 0, 0, 10, 10, 10), Body(9, 0, 10, 4, 10, 10, 2)},
                                 Settings(), nullptr));
  // Middle + top: centre (8 * 1 + 11 * 2) / 3 = 10, exactly at the base's edge, still balanced;
  // a heavier top moves it beyond.
  EXPECT_TRUE(StackInEquilibrium({base, middle, top}, Settings(), nullptr));
  const StackBody heavy_top = Body(9, 0, 20, 4, 10, 10, 3);  // (8 + 33) / 4 = 10.25 > 10
  EXPECT_FALSE(StackInEquilibrium({base, middle, heavy_top}, Settings(), nullptr));
}

// Tipping under a lateral load: a box of width w and height h on the floor tips when
// lateral_g > w / h (friction 0.5 keeps it from sliding below 0.5 g).
TEST(StackInEquilibrium, TallThinBoxTipsUnderLateralLoad) {
  const StackBody tall = Body(100, 100, 0, 10, 10, 40);  // h / w = 4: tips above 0.25 g
  const StackBody squat = Body(100, 100, 0, 40, 40, 40);
  EXPECT_TRUE(StackInEquilibrium({tall}, Settings(0.2), nullptr));
  EXPECT_FALSE(StackInEquilibrium({tall}, Settings(0.3), nullptr));
  EXPECT_TRUE(StackInEquilibrium({squat}, Settings(0.3), nullptr));
  EXPECT_TRUE(StackInEquilibrium({squat}, Settings(0), nullptr));
}

// lateral_g above the friction coefficient: the box slides unless walls on every loaded side
// hold it.
TEST(StackInEquilibrium, SlidesAboveFrictionUnlessWallsHoldIt) {
  const Dims bin{40, 40, 100};
  const StackBody filling = Body(0, 0, 0, 40, 40, 20);  // touches all four walls
  EXPECT_FALSE(StackInEquilibrium({filling}, Settings(0.6, false, bin), nullptr));
  EXPECT_TRUE(StackInEquilibrium({filling}, Settings(0.6, true, bin), nullptr));
  EXPECT_TRUE(StackInEquilibrium({filling}, Settings(0.4, false, bin), nullptr));
  // Touching only the walls at x = 0 and y = 0: the +x and +y loads push it off them.
  const StackBody corner = Body(0, 0, 0, 20, 20, 20);
  EXPECT_FALSE(StackInEquilibrium({corner}, Settings(0.6, true, bin), nullptr));
}

// Side contacts carry normal force only: a box beside another cannot be held up by it.
TEST(StackInEquilibrium, SideContactHoldsNothingUp) {
  const std::vector<StackBody> stack{Body(0, 0, 0, 10, 10, 10), Body(10, 0, 5, 10, 10, 10)};
  EXPECT_FALSE(StackInEquilibrium(stack, Settings(), nullptr));
}

TEST(StackInEquilibrium, LargeTicksAndMixedMasses) {
  const Length t = Length{1} << 29;
  const StackBody lower = Body(0, 0, 0, t, t, t, 500);
  EXPECT_TRUE(
      StackInEquilibrium({lower, Body(t / 2 - 1, 0, t, t, t, t, 0.01)}, Settings(), nullptr));
  EXPECT_FALSE(
      StackInEquilibrium({lower, Body(t / 2 + 1000, 0, t, t, t, t, 0.01)}, Settings(), nullptr));
}

TEST(StackInEquilibrium, CountsSolves) {
  StabilityStats stats;
  EXPECT_TRUE(StackInEquilibrium({Body(0, 0, 0, 10, 10, 10)}, Settings(), &stats));
  EXPECT_EQ(stats.lp_solves, 1);
  EXPECT_GE(stats.lp_seconds, 0);
  EXPECT_TRUE(StackInEquilibrium({Body(0, 0, 0, 10, 10, 10)}, Settings(0.2), &stats));
  EXPECT_EQ(stats.lp_solves, 5);  // four load cases
}

TEST(StackEquilibrium, AdmitsAndAdds) {
  StackEquilibrium eq(Settings());
  StabilityStats stats;
  const StackBody base = Body(0, 0, 0, 10, 10, 10);
  EXPECT_TRUE(eq.Admits(base, &stats));
  eq.Add(base);
  EXPECT_FALSE(eq.Admits(Body(6, 0, 10, 10, 10, 10), &stats));
  EXPECT_TRUE(eq.Admits(Body(4, 0, 10, 10, 10, 10), &stats));
  eq.Add(Body(4, 0, 10, 10, 10, 10));
  StackEquilibrium copy = eq;
  // Middle at 4 (centre 9) with a box on its far end: (9 + 2 * 12) / 3 = 11 > 10.
  EXPECT_FALSE(copy.Admits(Body(10, 0, 20, 4, 10, 10, 2), &stats));
  EXPECT_TRUE(copy.Admits(Body(4, 0, 20, 4, 10, 10, 2), &stats));
  EXPECT_GT(stats.lp_solves, 0);
}

// A random box dropped onto `built` on a small grid: it lands on the highest top below its
// footprint (collision-free, nothing above it), as planners build bins.
StackBody DropRandomBox(std::mt19937_64& rng, const std::vector<StackBody>& built,
                        const Dims& bin) {
  std::uniform_int_distribution<int> size(2, 6), mass_pick(1, 5);
  const Length dx = size(rng), dy = size(rng), dz = size(rng);
  const Length x = std::uniform_int_distribution<Length>(0, bin[0] - dx)(rng);
  const Length y = std::uniform_int_distribution<Length>(0, bin[1] - dy)(rng);
  Length z = 0;
  for (const StackBody& b : built) {
    if (FootprintOverlap(b.box, BoxAt({x, y, 0}, {dx, dy, 1})) > 0) z = std::max(z, b.box.hi.z);
  }
  return Body(x, y, z, dx, dy, dz, mass_pick(rng));
}

// Admits answers the whole stack's question at every step.
TEST(StackEquilibrium, AgreesWithTheWholeStackOnRandomStacks) {
  std::mt19937_64 rng(20261215);
  const Dims bin{12, 10, 100};
  int admitted = 0, refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double lateral = trial % 3 == 0 ? 0.2 : 0.0;
    const EquilibriumSettings settings = Settings(lateral, trial % 2 == 0, bin);
    StackEquilibrium eq(settings);
    std::vector<StackBody> built;
    for (int n = 0; n < 8; ++n) {
      const StackBody b = DropRandomBox(rng, built, bin);
      std::vector<StackBody> with = built;
      with.push_back(b);
      const bool whole = StackInEquilibrium(with, settings, nullptr);
      ASSERT_EQ(eq.Admits(b, nullptr), whole) << "trial " << trial << " body " << built.size();
      if (!whole) {
        ++refused;
        continue;  // a planner would not place it
      }
      ++admitted;
      eq.Add(b);
      built.push_back(b);
    }
  }
  EXPECT_GT(admitted, 300);
  EXPECT_GT(refused, 50);
}

}  // namespace
}  // namespace jp
