#include "core/stability/equilibrium.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <tuple>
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

// Under a lateral load a free column tips when its height exceeds width / lateral_g: Admits
// refuses the second box of a 10 x 10 column 60 high at 0.2 g (centre 5 + 0.2 x 30 > 10) with
// the tipping bound alone, before any LP, and agrees with the whole stack.
TEST(StackEquilibrium, TippingBoundRefusesAFreeColumnWithoutAnLp) {
  const EquilibriumSettings settings = Settings(0.2);
  StackEquilibrium eq(settings);
  const StackBody lower = Body(0, 0, 0, 10, 10, 30), upper = Body(0, 0, 30, 10, 10, 30);
  ASSERT_TRUE(eq.Admits(lower, nullptr));
  eq.Add(lower);
  StabilityStats stats;
  EXPECT_FALSE(eq.Admits(upper, &stats));
  EXPECT_EQ(stats.lp_solves, 0);
  EXPECT_FALSE(StackInEquilibrium({lower, upper}, settings, nullptr));
  // 35 high it stands (equal masses: 5 + 0.2 x 23.75 < 10): the bound refuses nothing that
  // balances.
  StackEquilibrium low(settings);
  low.Add(lower);
  EXPECT_TRUE(low.Admits(Body(0, 0, 30, 10, 10, 5), nullptr));
  EXPECT_TRUE(StackInEquilibrium({lower, Body(0, 0, 30, 10, 10, 5)}, settings, nullptr));
}

// Touching boxes lean on each other (the bound joins the neighbours a load pushes against): a
// row of three boxes along x, then a second tier on it; at every step Admits agrees with the
// whole stack (the outer columns of the second tier tip outwards, the row below stands).
TEST(StackEquilibrium, TippingBoundAgreesOnARowOfColumns) {
  const EquilibriumSettings settings = Settings(0.2);
  StackEquilibrium eq(settings);
  std::vector<StackBody> built;
  for (Length z : {0, 30}) {
    for (Length x : {0, 10, 20}) {
      const StackBody b = Body(x, 0, z, 10, 30, 30);
      std::vector<StackBody> with = built;
      with.push_back(b);
      const bool whole = StackInEquilibrium(with, settings, nullptr);
      ASSERT_EQ(eq.Admits(b, nullptr), whole) << "x " << x << " z " << z;
      if (!whole) continue;
      eq.Add(b);
      built.push_back(b);
    }
  }
  EXPECT_GE(built.size(), 3u);
}

// A refused candidate is remembered until the next Add: asked again, no LP is solved; after an
// Add the stack has changed and it is asked afresh.
TEST(StackEquilibrium, RemembersRefusalsUntilTheNextAdd) {
  StackEquilibrium eq(Settings());
  const StackBody base = Body(0, 0, 0, 10, 10, 10);
  eq.Add(base);
  const StackBody beyond = Body(6, 0, 10, 10, 10, 10);  // centre 11 past the edge at 10
  StabilityStats first, again, after;
  EXPECT_FALSE(eq.Admits(beyond, &first));
  EXPECT_GT(first.lp_solves, 0);
  EXPECT_FALSE(eq.Admits(beyond, &again));
  EXPECT_EQ(again.lp_solves, 0);
  StabilityStats heavier;  // another mass: another question
  EXPECT_FALSE(eq.Admits(Body(6, 0, 10, 10, 10, 10, 2), &heavier));
  EXPECT_GT(heavier.lp_solves, 0);
  eq.Add(Body(10, 0, 0, 10, 10, 10));  // now it rests on two boxes
  EXPECT_TRUE(eq.Admits(beyond, &after));
  EXPECT_GT(after.lp_solves, 0);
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

// Admits answers the whole stack's question at every step, whichever of the admitted
// candidates is added, through copies, and after a body added without Admits.
// Drops three random candidates on `built`; each must get from Admits the whole stack's answer.
// The admitted ones go to `accepted`.
void ProposeThree(std::mt19937_64& rng, const std::vector<StackBody>& built, const Dims& bin,
                  const EquilibriumSettings& settings, const StackEquilibrium& eq,
                  std::vector<StackBody>* accepted, int* admitted, int* refused) {
  for (int k = 0; k < 3; ++k) {
    const StackBody b = DropRandomBox(rng, built, bin);
    std::vector<StackBody> with = built;
    with.push_back(b);
    const bool whole = StackInEquilibrium(with, settings, nullptr);
    ASSERT_EQ(eq.Admits(b, nullptr), whole) << "candidate " << k;
    if (whole) accepted->push_back(b);
    (whole ? *admitted : *refused) += 1;
  }
}

TEST(StackEquilibrium, AgreesWithTheWholeStackOnRandomStacks) {
  std::mt19937_64 rng(20261215);
  const Dims bin{12, 10, 100};
  int admitted = 0, refused = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const double lateral = trial % 3 == 0 ? 0.2 : 0.0;
    const EquilibriumSettings settings = Settings(lateral, trial % 2 == 0, bin);
    StackEquilibrium eq(settings);
    std::vector<StackBody> built;
    for (int step = 0; step < 8; ++step) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " step " + std::to_string(step));
      std::vector<StackBody> accepted;
      ProposeThree(rng, built, bin, settings, eq, &accepted, &admitted, &refused);
      if (::testing::Test::HasFatalFailure()) return;
      if (accepted.empty()) continue;  // a planner would place none of them
      if (step == 5 && trial % 5 == 0) {
        eq = StackEquilibrium(eq);  // searches continue on copies
      }
      const StackBody& chosen = accepted[rng() % accepted.size()];
      if (step == 3 && trial % 7 == 0) {
        StackEquilibrium fresh(settings);  // Add without Admits: rebuilt from nothing
        for (const StackBody& b : built) fresh.Add(b);
        eq = fresh;
      }
      eq.Add(chosen);
      built.push_back(chosen);
    }
  }
  EXPECT_GT(admitted, 600);
  EXPECT_GT(refused, 180);
}

// Taller stacks on a wider grid, mostly under lateral loads and with several friction
// coefficients (0: the pyramid is the normal alone), so that Admits goes through its column,
// widened prism and down-closure stages and their bases are reused: it answers the whole
// stack's question at every step.
TEST(StackEquilibrium, AgreesWithTheWholeStackOnTallRandomStacks) {
  std::mt19937_64 rng(20261216);
  const Dims bin{20, 16, 200};
  int admitted = 0, refused = 0;
  for (int trial = 0; trial < 24; ++trial) {
    EquilibriumSettings settings = Settings(trial % 4 == 0 ? 0.0 : 0.2, trial % 2 == 1, bin);
    settings.friction = std::array<double, 3>{0.5, 0.3, 0.0}[trial % 3];
    StackEquilibrium eq(settings);
    std::vector<StackBody> built;
    for (int step = 0; step < 24; ++step) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " step " + std::to_string(step));
      std::vector<StackBody> accepted;
      ProposeThree(rng, built, bin, settings, eq, &accepted, &admitted, &refused);
      if (::testing::Test::HasFatalFailure()) return;
      if (accepted.empty()) continue;
      const StackBody& chosen = accepted[rng() % accepted.size()];
      if (step == 12 && trial % 3 == 0) eq = StackEquilibrium(eq);  // a copy keeps its bases
      eq.Add(chosen);
      built.push_back(chosen);
    }
  }
  EXPECT_GT(admitted, 500);
  EXPECT_GT(refused, 200);
}

// The lateral margin's inset (EquilibriumSettings::support_inset_per_height): a box resting on
// another carries its load only on the contact shrunk by that fraction of its own height on every
// side; the floor stays whole.
TEST(StackInEquilibrium, SupportInsetShrinksBoxOnBoxContactsOnly) {
  const StackBody lower = Body(0, 0, 0, 10, 10, 10);
  const StackBody upper = Body(4, 0, 10, 10, 10, 10);  // centre 9 on the contact [4, 10]
  EquilibriumSettings s = Settings();
  EXPECT_TRUE(StackInEquilibrium({lower, upper}, s, nullptr));
  s.support_inset_per_height = 0.09;  // inset 0.9: [4.9, 9.1] holds the centre
  EXPECT_TRUE(StackInEquilibrium({lower, upper}, s, nullptr));
  s.support_inset_per_height = 0.11;  // inset 1.1: [5.1, 8.9] does not
  EXPECT_FALSE(StackInEquilibrium({lower, upper}, s, nullptr));

  // A 10 x 10 x 40 box tips at 0.25 g on the floor or on a box of its footprint. Inset by f x 40
  // on a box, its half-width is 5 - 40 f: at 0.2 g it stands while 20 x 0.2 <= 5 - 40 f, f <=
  // 0.025 (the reserve of a lateral_margin 2 f: 0.2 + 2 f <= 0.25).
  const StackBody tall_on_floor = Body(0, 0, 0, 10, 10, 40);
  const StackBody pedestal = Body(0, 0, 0, 10, 10, 10);
  const StackBody tall_on_box = Body(0, 0, 10, 10, 10, 40);
  s = Settings(0.2);
  s.support_inset_per_height = 0.02;
  EXPECT_TRUE(StackInEquilibrium({pedestal, tall_on_box}, s, nullptr));
  s.support_inset_per_height = 0.03;
  EXPECT_FALSE(StackInEquilibrium({pedestal, tall_on_box}, s, nullptr));
  s.support_inset_per_height = 0.5;  // the whole contact collapses to its centre
  EXPECT_FALSE(StackInEquilibrium({pedestal, tall_on_box}, s, nullptr));
  EXPECT_TRUE(StackInEquilibrium({tall_on_floor}, s, nullptr));  // the floor: whole
}

// With an inset, Admits still answers the whole stack's question (every stage sees the same
// inset contacts, the tipping bound too), and what it admits balances without the inset (a
// restriction); on these stacks the inset refuses some candidates that balance without it.
TEST(StackEquilibrium, InsetAgreesWithTheWholeStackAndIsARestriction) {
  std::mt19937_64 rng(20261217);
  const Dims bin{12, 10, 100};
  int admitted = 0, refused_by_inset = 0;
  for (int trial = 0; trial < 60; ++trial) {
    EquilibriumSettings settings = Settings(trial % 3 == 0 ? 0.0 : 0.2, trial % 4 == 0, bin);
    settings.support_inset_per_height = std::array<double, 3>{0.05, 0.1, 0.2}[trial % 3];
    EquilibriumSettings whole_contacts = settings;
    whole_contacts.support_inset_per_height = 0;
    StackEquilibrium eq(settings);
    std::vector<StackBody> built;
    for (int step = 0; step < 8; ++step) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " step " + std::to_string(step));
      std::vector<StackBody> accepted;
      for (int k = 0; k < 3; ++k) {
        const StackBody b = DropRandomBox(rng, built, bin);
        std::vector<StackBody> with = built;
        with.push_back(b);
        const bool inset = StackInEquilibrium(with, settings, nullptr);
        const bool plain = StackInEquilibrium(with, whole_contacts, nullptr);
        ASSERT_EQ(eq.Admits(b, nullptr), inset) << "candidate " << k;
        if (inset) {
          ASSERT_TRUE(plain) << "candidate " << k;
          accepted.push_back(b);
          ++admitted;
        } else if (plain) {
          ++refused_by_inset;
        }
      }
      if (accepted.empty()) continue;
      const StackBody& chosen = accepted[rng() % accepted.size()];
      eq.Add(chosen);
      built.push_back(chosen);
    }
  }
  EXPECT_GT(admitted, 200);
  EXPECT_GT(refused_by_inset, 20);
}

// A 1200 x 800 pallet (mm ticks) built layer by layer with random cartons (sides multiples of
// 50 mm, 120-250 kg/m^3; one size per layer until it fits no more, then others): each carton
// goes to the frontmost, then leftmost grid position of the current layer with at least 75 % of
// its base on the layer below that Admits accepts; after three cartons that fit nowhere the next
// layer opens.
struct PalletBuild {
  std::vector<StackBody> placed;
  int layers = 1;
  int admits = 0, refused = 0;
  std::vector<int> solves_histogram = std::vector<int>(8, 0);  // Admits by LP solves
  StabilityStats accepted_stats, all_stats;  // the accepted units' Admits; all Admits
  double admits_cpu_seconds = 0;             // thread CPU time in Admits (the machine is shared)
  std::vector<int> closure_sizes;            // each accepted unit's down-closure (LP bodies)
};

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int DownClosureSize(const std::vector<StackBody>& placed, const StackBody& unit) {
  std::vector<const StackBody*> closure{&unit};
  std::vector<char> in(placed.size(), 0);
  for (size_t next = 0; next < closure.size(); ++next) {
    for (size_t i = 0; i < placed.size(); ++i) {
      if (!in[i] && placed[i].box.hi.z == closure[next]->box.lo.z &&
          FootprintOverlap(placed[i].box, closure[next]->box) > 0) {
        in[i] = 1;
        closure.push_back(&placed[i]);
      }
    }
  }
  return static_cast<int>(closure.size());
}

PalletBuild BuildPallet(std::uint64_t seed, int units, const EquilibriumSettings& settings) {
  std::mt19937_64 rng(seed);
  PalletBuild out;
  StackEquilibrium eq(settings);
  const Length step = 50;
  std::uniform_int_distribution<Length> side(3, 6), height(2, 6);
  Length base = 0, layer_height = height(rng) * step;
  int misses = 0, in_layer = 0;  // cartons that did not fit, and that did, in this layer
  Dims dims{side(rng) * step, side(rng) * step, layer_height};
  while (static_cast<int>(out.placed.size()) < units && (in_layer > 0 || misses < 20)) {
    const double density = std::uniform_real_distribution<double>(120, 250)(rng);
    const double mass = density * dims[0] * dims[1] * dims[2] * 1e-9;
    bool placed = false;
    for (Length y = 0; !placed && y < settings.bin[1]; y += step) {
      for (Length x = 0; !placed && x < settings.bin[0]; x += step) {
        for (int turn = 0; !placed && turn < 2; ++turn) {
          const Dims d = turn == 0 ? dims : Dims{dims[1], dims[0], dims[2]};
          if (x + d[0] > settings.bin[0] || y + d[1] > settings.bin[1]) continue;
          const StackBody unit{BoxAt({x, y, base}, d), mass};
          Area supported = 0;
          bool collides = false;
          for (const StackBody& b : out.placed) {
            collides = collides || Overlaps(b.box, unit.box);
            if (b.box.hi.z == base) supported += FootprintOverlap(b.box, unit.box);
          }
          if (collides || (base > 0 && 4 * supported < 3 * d[0] * d[1])) continue;
          StabilityStats stats;
          ++out.admits;
          const double cpu = ThreadCpuSeconds();
          const bool ok = eq.Admits(unit, &stats);
          out.admits_cpu_seconds += ThreadCpuSeconds() - cpu;
          ++out.solves_histogram[std::min<std::int64_t>(stats.lp_solves, 7)];
          out.all_stats.lp_solves += stats.lp_solves;
          out.all_stats.lp_seconds += stats.lp_seconds;
          if (!ok) {
            ++out.refused;
            continue;
          }
          out.accepted_stats.lp_solves += stats.lp_solves;
          out.accepted_stats.lp_seconds += stats.lp_seconds;
          out.closure_sizes.push_back(DownClosureSize(out.placed, unit));
          eq.Add(unit);
          out.placed.push_back(unit);
          placed = true;
        }
      }
    }
    if (placed) {
      ++in_layer;
    } else if (++misses >= 3 && in_layer > 0) {  // next layer
      ++out.layers;
      base += layer_height;
      layer_height = height(rng) * step;
      misses = in_layer = 0;
      dims = {side(rng) * step, side(rng) * step, layer_height};
    } else if (!placed) {
      dims = {side(rng) * step, side(rng) * step, layer_height};
    }
  }
  return out;
}

// The figures of docs/stability.md ("Equilibrium LP"); the test itself checks that the built
// stack is in equilibrium as a whole, and prints the figures.
TEST(StackEquilibrium, PalletBuiltUnitByUnit) {
  // lateral_g 0.2 on fewer units: its restricted LPs often fail and fall back (docs).
  for (auto [lateral, default_units] : {std::pair{0.0, 200}, std::pair{0.2, 60}}) {
    EquilibriumSettings settings = Settings(lateral, false, {1200, 800, 100000});
    const auto start = std::chrono::steady_clock::now();
    const int units =
        std::getenv("JP_PALLET_UNITS") ? std::atoi(std::getenv("JP_PALLET_UNITS")) : default_units;
    const PalletBuild build = BuildPallet(8, units, settings);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(build.placed.size(), static_cast<size_t>(units));
    StabilityStats whole;
    EXPECT_TRUE(StackInEquilibrium(build.placed, settings, &whole));
    Length top = 0;
    for (const StackBody& b : build.placed) top = std::max(top, b.box.hi.z);
    double mean_closure = 0;
    int max_closure = 0;
    for (int c : build.closure_sizes) {
      mean_closure += c;
      max_closure = std::max(max_closure, c);
    }
    mean_closure /= build.closure_sizes.size();
    std::printf(
        "lateral_g %.1f: %zu units in %d layers, height %lld mm; %d Admits (%d refused), "
        "%lld LP solves, %.3f s wall in LPs, %.3f s CPU in Admits; the accepted units' Admits: "
        "%lld solves, %.3f s wall; down-closure mean %.1f max %d bodies; whole stack once: "
        "%lld solves %.3f s; build %.2f s wall\n",
        lateral, build.placed.size(), build.layers, static_cast<long long>(top), build.admits,
        build.refused, static_cast<long long>(build.all_stats.lp_solves),
        build.all_stats.lp_seconds, build.admits_cpu_seconds,
        static_cast<long long>(build.accepted_stats.lp_solves), build.accepted_stats.lp_seconds,
        mean_closure, max_closure, static_cast<long long>(whole.lp_solves), whole.lp_seconds,
        seconds);
    std::printf("  Admits by LP solves:");
    for (size_t k = 0; k < build.solves_histogram.size(); ++k) {
      std::printf(" %zu:%d", k, build.solves_histogram[k]);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
}

// A pallet's floor pushes only on the deck [0, 100) x [0, 100): a box overhanging it tips once
// its centre is beyond the deck's edge, as over a support's edge.
TEST(StackInEquilibrium, PalletDeckEdgeTipsAnOverhangingBox) {
  EquilibriumSettings pallet = Settings(0, false, {100, 100, 100});
  pallet.deck = Box{{0, 0, -1}, {100, 100, 0}};
  EXPECT_TRUE(StackInEquilibrium({Body(-40, 0, 0, 100, 100, 50)}, pallet, nullptr));   // x 10
  EXPECT_FALSE(StackInEquilibrium({Body(-60, 0, 0, 100, 100, 50)}, pallet, nullptr));  // x -10
  EXPECT_FALSE(StackInEquilibrium({Body(-30, 0, 0, 30, 100, 50)}, pallet, nullptr));   // all off
  // Without the deck the floor is under the whole base.
  EXPECT_TRUE(StackInEquilibrium({Body(-60, 0, 0, 100, 100, 50)}, Settings(), nullptr));
  // The incremental form agrees.
  StackEquilibrium build(pallet);
  EXPECT_FALSE(build.Admits({BoxAt({-60, 0, 0}, {100, 100, 50}), 1}, nullptr));
  EXPECT_TRUE(build.Admits({BoxAt({-40, 0, 0}, {100, 100, 50}), 1}, nullptr));
}

}  // namespace
}  // namespace jp
