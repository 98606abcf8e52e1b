#include "core/check/stability_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/check/checker.h"
#include "core/stability/mass.h"

namespace jp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// For tests of the other rules: the declared figures are not compared.
const CheckTolerances kFiguresUnchecked{kInf, kInf};

class Collect : public ViolationSink {
 public:
  bool full() const override { return false; }
  void Add(Violation v) override { found.push_back(std::move(v)); }
  std::vector<Violation> found;
};

ItemType Item(std::string sku, Dims size, double weight, std::int64_t quantity = 10) {
  ItemType it;
  it.sku = std::move(sku);
  it.size = size;
  it.quantity = quantity;
  it.weight = weight;
  it.rotation = Rotation::kNone;
  return it;
}

struct Order {
  std::vector<ItemType> items;
  StabilityLevel level = StabilityLevel::kSupport;
  Length com_margin = 0;
  double lateral_g = 0;
  double friction = 0.5;
  BinType bin{{1000, 1000, 1000}};
};

Instance Make(const Order& o) {
  InstanceBuilder b;
  b.SetBin(o.bin);
  for (const ItemType& it : o.items) b.AddItem(it);
  PackingOptions options;
  options.min_support = 0;
  options.stability.level = o.level;
  options.stability.com_margin = o.com_margin;
  options.stability.lateral_g = o.lateral_g;
  options.stability.friction = o.friction;
  b.SetOptions(options);
  Result<Instance> in = std::move(b).Build();
  EXPECT_TRUE(in.ok()) << in.status().ToString();
  return std::move(in).value();
}

// Placements in sequence order unless given.
struct Put {
  int item;
  Point at;
  int sequence = -1;
};

PackedBin Bin(const Instance& in, const std::vector<Put>& puts) {
  PackedBin bin;
  std::vector<std::int64_t> next(in.items().size(), 0);
  for (std::size_t k = 0; k < puts.size(); ++k) {
    Placement p;
    p.item = puts[k].item;
    p.unit = next[p.item]++;
    p.position = puts[k].at;
    p.size = in.items()[p.item].size;
    p.sequence = puts[k].sequence >= 0 ? puts[k].sequence : static_cast<int>(k);
    bin.placements.push_back(p);
  }
  return bin;
}

std::vector<std::string> Check(const Instance& in, const PackedBin& bin,
                               const CheckTolerances& tolerances = kFiguresUnchecked,
                               StabilityCheckStats* stats = nullptr) {
  Collect sink;
  CheckBinStability(in, StabilityMasses(in), 0, bin, tolerances, sink, stats);
  std::vector<std::string> out;
  for (const Violation& v : sink.found) out.push_back(Describe(v));
  return out;
}

std::string Joined(const std::vector<std::string>& v) {
  std::string all;
  for (const std::string& s : v) all += s + "\n";
  return all;
}

void ExpectMentions(const std::vector<std::string>& found, const std::string& needle) {
  EXPECT_TRUE(
      std::any_of(found.begin(), found.end(),
                  [&](const std::string& v) { return v.find(needle) != std::string::npos; }))
      << "no violation mentions '" << needle << "' in:\n"
      << Joined(found);
}

// ---- The sources' worked examples ----------------------------------------------------------

// A 100 cube on the floor, a 100 x 100 x 50 box on it shifted 60 along x: its centre (x 110)
// lies 10 beyond the support edge (x 100).
Order OverTheEdge(StabilityLevel level) {
  Order o;
  o.items = {Item("base", {100, 100, 100}, 10), Item("top", {100, 100, 50}, 5)};
  o.level = level;
  return o;
}

TEST(StabilityCheck, CentreOfMassOverTheEdgeFailsCom) {
  const Instance in = Make(OverTheEdge(StabilityLevel::kCom));
  const auto found = Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {60, 0, 100}}}));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0], "bin 0 placement 1: com_margin -10 ticks below the order's 0 at step 1");
}

TEST(StabilityCheck, CentreOfMassOverTheEdgeFailsEquilibrium) {
  const Instance in = Make(OverTheEdge(StabilityLevel::kEquilibrium));
  const auto found = Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {60, 0, 100}}}));
  ExpectMentions(found, "com_margin -10 ticks");
  ExpectMentions(found,
                 "bin 0 placement 1: the stack is not in static equilibrium under gravity "
                 "at step 1, when this unit is placed");
}

TEST(StabilityCheck, CentreOfMassJustInsideTheEdgePasses) {
  const Instance in = Make(OverTheEdge(StabilityLevel::kEquilibrium));
  const auto found = Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {40, 0, 100}}}));
  EXPECT_TRUE(found.empty()) << Joined(found);
}

// A pallet 1000 x 1000 with overhang 100 per side: only the deck [0, 1000)^2 carries weight. A
// 100 cube overhanging the edge x = 0 by 60 has its centre (x -10) 10 beyond the deck's edge:
// the worked example above with the deck's edge as the support's.
Order OverTheDeckEdge(StabilityLevel level) {
  Order o;
  o.items = {Item("base", {100, 100, 100}, 10), Item("top", {100, 100, 50}, 5)};
  o.level = level;
  o.bin.overhang = {100, 100};
  return o;
}

TEST(StabilityCheck, PalletCentreOfMassBeyondTheDeckEdgeFailsCom) {
  const Instance in = Make(OverTheDeckEdge(StabilityLevel::kCom));
  const auto found = Check(in, Bin(in, {{0, {-60, 0, 0}}}));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0], "bin 0 placement 0: com_margin -10 ticks below the order's 0 at step 0");
  EXPECT_TRUE(Check(in, Bin(in, {{0, {-40, 0, 0}}})).empty());
}

TEST(StabilityCheck, PalletCentreOfMassBeyondTheDeckEdgeFailsEquilibrium) {
  const Instance in = Make(OverTheDeckEdge(StabilityLevel::kEquilibrium));
  ExpectMentions(Check(in, Bin(in, {{0, {-60, 0, 0}}})),
                 "bin 0 placement 0: the stack is not in static equilibrium under gravity "
                 "at step 0, when this unit is placed");
  // The base inside the deck's edge (centre x 10, mass 10) with a top on its overhanging part:
  // at x -60 (centre -10, mass 5) the resultant stays on the deck (x 3.3); at x -90 (centre -40,
  // on the base's edge) it goes beyond it (x -6.7): fine alone, not with its load.
  const auto holds = Check(in, Bin(in, {{0, {-40, 0, 0}}, {1, {-60, 0, 100}}}));
  EXPECT_TRUE(holds.empty()) << Joined(holds);
  const auto tips = Check(in, Bin(in, {{0, {-40, 0, 0}}, {1, {-90, 0, 100}}}));
  ExpectMentions(tips,
                 "bin 0 placement 0: com_margin -6.66667 ticks below the order's 0 "
                 "at step 1, when bin 0 placement 1 is placed");
  ExpectMentions(tips,
                 "bin 0 placement 1: the stack is not in static equilibrium under gravity "
                 "at step 1");
}

TEST(StabilityCheck, PalletUnitEntirelyOffTheDeckTouchesNothing) {
  Order o = OverTheDeckEdge(StabilityLevel::kCom);
  o.items = {Item("slim", {100, 100, 100}, 1)};
  o.bin.overhang = {100, 100};
  const Instance in = Make(o);
  ExpectMentions(Check(in, Bin(in, {{0, {-100, 0, 0}}})), "touches nothing below");
}

// A 300-long plank over two 100 cubes 100 apart: its centre lies between them.
TEST(StabilityCheck, BridgeOverTwoBoxesPasses) {
  Order o;
  o.items = {Item("pier", {100, 100, 100}, 10), Item("plank", {300, 100, 20}, 30)};
  o.level = StabilityLevel::kEquilibrium;
  // The plank's centre is 50 from its hull's nearest edge (y = 0 or 100). Each pier carries
  // 15 kg at its inner edge: its resultant moves from x 50 to (10 * 50 + 15 * 100) / 25 = 80,
  // 20 from its edge.
  o.com_margin = 20;
  const Instance in = Make(o);
  const std::vector<Put> bridge = {{0, {0, 0, 0}}, {0, {200, 0, 0}}, {1, {0, 0, 100}}};
  const auto found = Check(in, Bin(in, bridge));
  EXPECT_TRUE(found.empty()) << Joined(found);
  o.com_margin = 21;
  const Instance strict = Make(o);
  const auto more = Check(strict, Bin(strict, bridge));
  ASSERT_EQ(more.size(), 2u) << Joined(more);
  EXPECT_EQ(more[0],
            "bin 0 placement 0: com_margin 20 ticks below the order's 21 at step 2, "
            "when bin 0 placement 2 is placed");
}

// F on the floor (x 0..100); L (mass 1, x 30..130) on it, centre 80: fine alone (margin 20).
// U (mass 3, x 70..170) on L, centre 120, inside its contact 70..130. U's load reaches L at
// x 120, so L's resultant moves to (80 + 3 * 120) / 4 = 110, beyond F's edge at 100.
Order OverhangingStack(StabilityLevel level) {
  Order o;
  o.items = {Item("F", {100, 100, 100}, 10), Item("L", {100, 100, 50}, 1),
             Item("U", {100, 100, 50}, 3)};
  o.level = level;
  return o;
}
std::vector<Put> OverhangingPuts() {
  return {{0, {0, 0, 0}}, {1, {30, 0, 100}}, {2, {70, 0, 150}}};
}

TEST(StabilityCheck, OverhangingStackFailsThroughTheLoadPath) {
  const Instance in = Make(OverhangingStack(StabilityLevel::kCom));
  const auto found = Check(in, Bin(in, OverhangingPuts()));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0],
            "bin 0 placement 1: com_margin -10 ticks below the order's 0 at step 2, when bin 0 "
            "placement 2 is placed");
  // Without U the stack is fine.
  const auto two = Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {30, 0, 100}}}));
  EXPECT_TRUE(two.empty()) << Joined(two);
}

TEST(StabilityCheck, OverhangingStackFailsEquilibrium) {
  const Instance in = Make(OverhangingStack(StabilityLevel::kEquilibrium));
  ExpectMentions(Check(in, Bin(in, OverhangingPuts())),
                 "bin 0 placement 2: the stack is not in static equilibrium under gravity at "
                 "step 2");
  const auto two = Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {30, 0, 100}}}));
  EXPECT_TRUE(two.empty()) << Joined(two);
}

// A cantilever (mass 1, x 50..250) over F's edge (x 100) is held by a counterweight (mass 10,
// x 50..100) placed on its inner end, but only after it: the final stack stands, step 1 does not.
TEST(StabilityCheck, UnstableOnlyInAnIntermediateStep) {
  for (StabilityLevel level : {StabilityLevel::kCom, StabilityLevel::kEquilibrium}) {
    Order o;
    o.items = {Item("F", {100, 100, 100}, 10), Item("lever", {200, 100, 20}, 1),
               Item("weight", {50, 100, 50}, 10)};
    o.level = level;
    const Instance in = Make(o);
    const auto found = Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {50, 0, 100}}, {2, {50, 0, 120}}}));
    ExpectMentions(found, "bin 0 placement 1: com_margin -50 ticks below the order's 0 at step 1");
    if (level == StabilityLevel::kEquilibrium) {
      ExpectMentions(found,
                     "bin 0 placement 1: the stack is not in static equilibrium under "
                     "gravity at step 1");
    }
    // The final stack alone (as when the sequence says nothing about steps) is fine.
    const auto final_only =
        Check(in, Bin(in, {{0, {0, 0, 0}, 0}, {1, {50, 0, 100}, 2}, {2, {50, 0, 120}, 1}}));
    EXPECT_TRUE(final_only.empty()) << Joined(final_only);
  }
}

// ---- Lateral loads and walls ---------------------------------------------------------------

// A 100 x 100 x 400 box tips under a lateral load a once a * 200 > 50 (half its width), so at
// a > 0.25 g; friction 0.5 keeps it from sliding.
TEST(StabilityCheck, LateralLoadTipsATallBox) {
  Order o;
  o.items = {Item("tall", {100, 100, 400}, 20)};
  o.level = StabilityLevel::kEquilibrium;
  o.lateral_g = 0.2;
  Instance in = Make(o);
  StabilityCheckStats stats;
  auto found = Check(in, Bin(in, {{0, {450, 450, 0}}}), kFiguresUnchecked, &stats);
  EXPECT_TRUE(found.empty()) << Joined(found);
  EXPECT_EQ(stats.lp_solves, 4);  // four load cases
  o.lateral_g = 0.3;
  in = Make(o);
  found = Check(in, Bin(in, {{0, {450, 450, 0}}}));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0],
            "bin 0 placement 0: the stack is not in static equilibrium under gravity and "
            "lateral_g 0.3 along +x; gravity and lateral_g 0.3 along -x; gravity and lateral_g "
            "0.3 along +y; gravity and lateral_g 0.3 along -y at step 0, when this unit is placed "
            "(later steps not checked)");
}

TEST(StabilityCheck, LateralLoadSlidesAFlatBoxBeyondFriction) {
  Order o;
  o.items = {Item("flat", {400, 400, 50}, 20)};
  o.level = StabilityLevel::kEquilibrium;
  o.friction = 0.2;
  o.lateral_g = 0.15;
  Instance in = Make(o);
  EXPECT_TRUE(Check(in, Bin(in, {{0, {0, 0, 0}}})).empty());
  o.lateral_g = 0.25;
  in = Make(o);
  ExpectMentions(Check(in, Bin(in, {{0, {0, 0, 0}}})), "not in static equilibrium");
}

// The tall box in a tote it fills across: the walls hold it at 0.3 g, open sides do not.
TEST(StabilityCheck, WallsCarryLateralLoads) {
  Order o;
  o.items = {Item("tall", {100, 100, 400}, 20)};
  o.level = StabilityLevel::kEquilibrium;
  o.lateral_g = 0.3;
  o.bin = {{100, 100, 500}};
  o.bin.walls = true;
  Instance in = Make(o);
  auto found = Check(in, Bin(in, {{0, {0, 0, 0}}}));
  EXPECT_TRUE(found.empty()) << Joined(found);
  o.bin.walls = false;
  in = Make(o);
  ExpectMentions(Check(in, Bin(in, {{0, {0, 0, 0}}})), "not in static equilibrium");
  // Walls carry no weight: a box hanging over nothing against a wall still falls.
  o.lateral_g = 0;
  o.bin = {{200, 100, 500}};
  o.bin.walls = true;
  o.items.push_back(Item("shelf", {100, 100, 50}, 1));
  in = Make(o);
  ExpectMentions(Check(in, Bin(in, {{0, {100, 0, 0}}, {1, {0, 0, 200}}})),
                 "bin 0 placement 1: touches nothing below");
}

// Side contacts are normal-only, but they do push: a box resting on a pad near its far edge
// leans against a column like a ladder against a wall. About the pad's outer edge (x 200, z 10)
// its weight W at x 150 needs a couple of 50 W; the column's push H at most at z 110 with the
// pad's friction -H gives 100 H, and H <= friction * W. So it stands with friction 0.6, not 0.3
// (the com level, which knows no side forces, fails it either way).
TEST(StabilityCheck, SideContactsPushLikeAWallOnALadder) {
  for (double friction : {0.6, 0.3}) {
    Order o;
    o.items = {Item("column", {100, 100, 400}, 20), Item("box", {100, 100, 100}, 1),
               Item("pad", {10, 100, 10}, 1)};
    o.level = StabilityLevel::kEquilibrium;
    o.friction = friction;
    const Instance in = Make(o);
    const auto found = Check(in, Bin(in, {{0, {0, 0, 0}}, {2, {190, 0, 0}}, {1, {100, 0, 10}}}));
    ExpectMentions(found, "bin 0 placement 2: com_margin -40 ticks below the order's 0 at step 2");
    const bool falls = std::any_of(found.begin(), found.end(), [](const std::string& v) {
      return v.find("not in static equilibrium under gravity at step 2") != std::string::npos;
    });
    EXPECT_EQ(falls, friction < 0.5) << friction << "\n" << Joined(found);
  }
}

// ---- Load bearing, stackable, pick classes, cog window -------------------------------------

TEST(StabilityCheck, MaxLoad) {
  Order o;
  o.items = {Item("crate", {100, 100, 100}, 10), Item("sack", {100, 100, 50}, 41.5)};
  o.items[0].max_load = 30;
  const Instance in = Make(o);
  const auto found = Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {0, 0, 100}}}));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0], "bin 0 placement 0: carries 41.5 kg, max_load 30");
  // Carried through a unit in between, spread by contact area: the sack on two crates puts
  // 20.75 kg on each, within 30.
  const auto spread = Check(in, Bin(in, {{0, {0, 0, 0}}, {0, {100, 0, 0}}, {1, {50, 0, 100}}}));
  EXPECT_TRUE(spread.empty()) << Joined(spread);
}

TEST(StabilityCheck, Stackable) {
  Order o;
  o.items = {Item("eggs", {100, 100, 100}, 1), Item("box", {100, 100, 50}, 1)};
  o.items[0].stackable = false;
  const Instance in = Make(o);
  const auto found = Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {50, 0, 100}}}));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0], "bin 0 placement 1: rests on unstackable bin 0 placement 0");
  // Beside it is fine.
  EXPECT_TRUE(Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {100, 0, 0}}})).empty());
}

Order Classes(std::vector<int> pick_classes) {
  Order o;
  for (std::size_t k = 0; k < pick_classes.size(); ++k) {
    o.items.push_back(Item("c" + std::to_string(k), {100, 100, 100}, 1));
    o.items.back().pick_class = pick_classes[k];
  }
  return o;
}

TEST(StabilityCheck, PickClassInSequence) {
  const Instance in = Make(Classes({3, 1, 2, 0}));
  // Side by side on the floor: 3, then 2 (fine), then 1 (two below 3), then 0 (exempt).
  const auto found =
      Check(in, Bin(in, {{0, {0, 0, 0}}, {2, {100, 0, 0}}, {1, {200, 0, 0}}, {3, {300, 0, 0}}}));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0],
            "bin 0 placement 2: pick_class 1 is placed after bin 0 placement 0 of "
            "pick_class 3");
  EXPECT_TRUE(
      Check(in, Bin(in, {{1, {0, 0, 0}}, {2, {100, 0, 0}}, {0, {200, 0, 0}}, {3, {300, 0, 0}}}))
          .empty());
}

TEST(StabilityCheck, PickClassInResting) {
  const Instance in = Make(Classes({1, 2, 3, 0, 4}));
  // Sequence 1, 2, 3 (fine as a sequence) but stacked 3 on 2 on 1... the right way round.
  EXPECT_TRUE(Check(in, Bin(in, {{0, {0, 0, 0}}, {1, {0, 0, 100}}, {2, {0, 0, 200}}})).empty());
  // Class 1 on 2 on 3, placed in the order that keeps the sequence rule (by the sequence
  // numbers given, 1 first): the resting rule still sees class 1 on 3 through 2.
  const auto through =
      Check(in, Bin(in, {{2, {0, 0, 0}, 2}, {1, {0, 0, 100}, 1}, {0, {0, 0, 200}, 0}}));
  ExpectMentions(through,
                 "bin 0 placement 2: pick_class 1 rests on bin 0 placement 0 of "
                 "pick_class 3, through the units under it");
  // Through a unit of no class: 1 on 0 on 4.
  const auto direct =
      Check(in, Bin(in, {{4, {0, 0, 0}, 2}, {3, {0, 0, 100}, 1}, {0, {0, 0, 200}, 0}}));
  ExpectMentions(direct,
                 "bin 0 placement 2: pick_class 1 rests on bin 0 placement 0 of "
                 "pick_class 4, through the units under it");
  const auto on_top = Check(in, Bin(in, {{4, {0, 0, 0}}, {0, {0, 0, 100}}}));
  ExpectMentions(on_top,
                 "bin 0 placement 1: pick_class 1 rests on bin 0 placement 0 of "
                 "pick_class 4");
  ExpectMentions(on_top,
                 "bin 0 placement 1: pick_class 1 is placed after bin 0 placement 0 of "
                 "pick_class 4");
}

TEST(StabilityCheck, CogWindow) {
  Order o;
  o.items = {Item("a", {200, 200, 100}, 10)};
  o.bin.cog_window = CogWindow{400, 400, 600, 600, 0.5};
  Instance in = Make(o);
  EXPECT_TRUE(Check(in, Bin(in, {{0, {400, 400, 0}}})).empty());  // cog (500, 500, 50)
  EXPECT_TRUE(Check(in, Bin(in, {{0, {500, 300, 0}}})).empty());  // (600, 400) on the edge
  auto found = Check(in, Bin(in, {{0, {501, 400, 0}}}));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0],
            "bin 0: centre of gravity (601, 500, 50) lies outside cog_window x [400, 600], "
            "y [400, 600]");
  o.bin.cog_window->max_height_fraction = 0.4;
  in = Make(o);
  found = Check(in, Bin(in, {{0, {400, 400, 0}}}));
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0], "bin 0: centre of gravity height 50 is over 0.4 of the load height 100");
}

// ---- Declared figures ----------------------------------------------------------------------

// A (100 cube, 10 kg) with B (50 cube, 5 kg) on its corner. B: load 0, margin 25 (its centre
// (25, 25) in its 50 x 50 contact). A: load 5, B's share acting at (25, 25), so A's resultant is
// (10 * 50 + 5 * 25) / 15 = 41.667 in x and y, margin 41.667 to the floor hull (A's base).
// cog: ((500 + 125) / 15, same, (500 + 625) / 15) = (41.667, 41.667, 75).
class DeclaredFigures : public ::testing::Test {
 protected:
  DeclaredFigures() {
    Order o;
    o.items = {Item("A", {100, 100, 100}, 10), Item("B", {50, 50, 50}, 5)};
    in_ = Make(o);
    bin_ = Bin(in_, {{0, {0, 0, 0}}, {1, {0, 0, 100}}});
    bin_.placements[0].load = 5;
    bin_.placements[0].com_margin = 125.0 / 3;
    bin_.placements[1].load = 0;
    bin_.placements[1].com_margin = 25;
    bin_.cog = {125.0 / 3, 125.0 / 3, 75};
  }
  std::vector<std::string> Strict() const { return Check(in_, bin_, CheckTolerances{}); }
  Instance in_;
  PackedBin bin_;
};

TEST_F(DeclaredFigures, RightFiguresPass) { EXPECT_TRUE(Strict().empty()) << Joined(Strict()); }

TEST_F(DeclaredFigures, WrongLoad) {
  bin_.placements[0].load = 4;
  const auto found = Strict();
  ASSERT_EQ(found.size(), 1u) << Joined(found);
  EXPECT_EQ(found[0], "bin 0 placement 0: declares load 4 kg but carries 5 kg");
  // Within a rounding tolerance it passes.
  bin_.placements[0].load = 5.004;
  EXPECT_TRUE(Check(in_, bin_, CheckTolerances{1e-6, 0.005}).empty());
}

TEST_F(DeclaredFigures, WrongMargin) {
  bin_.placements[1].com_margin = 24;
  ExpectMentions(Strict(), "bin 0 placement 1: declares com_margin 24 but its margin is 25 ticks");
  // NaN declares nothing (a plan document without the figure): not compared.
  bin_.placements[1].com_margin = kNaN;
  EXPECT_TRUE(Strict().empty()) << Joined(Strict());
  bin_.placements[1].com_margin = 25.4;
  EXPECT_TRUE(Check(in_, bin_, CheckTolerances{0.5, 1e-6}).empty());
}

TEST_F(DeclaredFigures, NaNOnlyForAUnitTouchingNothingBelow) {
  // B lifted 10 off A: it touches nothing (allowed by min_support 0), so its margin is NaN and
  // its weight reaches nobody.
  bin_.placements[1].position.z = 110;
  bin_.placements[0].load = 0;
  bin_.placements[0].com_margin = 50;
  bin_.cog = {125.0 / 3, 125.0 / 3, (500.0 + 5 * 135) / 15};
  bin_.placements[1].com_margin = 25;
  ExpectMentions(Strict(),
                 "bin 0 placement 1: declares com_margin 25 but touches nothing below (NaN)");
  bin_.placements[1].com_margin = kNaN;
  EXPECT_TRUE(Strict().empty()) << Joined(Strict());
}

TEST_F(DeclaredFigures, WrongCog) {
  bin_.cog[2] = 74;
  ExpectMentions(Strict(),
                 "bin 0: declares cog (41.66666667, 41.66666667, 74) but its centre "
                 "of gravity is (41.66666667, 41.66666667, 75)");
}

// Through CheckPlan: a violation counts in the report's cap like any other.
TEST(StabilityCheck, CheckPlanReportsAndCaps) {
  Order o;
  o.items = {Item("crate", {10, 10, 10}, 1, 150)};
  o.items[0].max_load = 0;
  o.bin = {{1000, 10, 1500}};
  const Instance in = Make(o);
  Solution s;
  s.bins.resize(1);
  for (int k = 0; k < 150; ++k) {
    Placement p;
    p.item = 0;
    p.unit = k;
    p.position = {0, 0, 10 * k};
    p.size = {10, 10, 10};
    p.sequence = k;
    p.load = 149 - k;
    p.com_margin = 5;
    s.bins[0].placements.push_back(p);
  }
  s.bins[0].cog = {5, 5, 750};
  s.volume_lower_bound = 1;
  CheckReport r = CheckPlan(in, s);
  EXPECT_TRUE(r.capped);
  ASSERT_EQ(r.found.size(), 100u);
  EXPECT_EQ(r.violations[0], "bin 0 placement 0: carries 149 kg, max_load 0");
  // With the load allowed, the declared figures are right.
  o.items[0].max_load = kInf;
  const Instance free = Make(o);
  r = CheckPlan(free, s);
  EXPECT_TRUE(r.ok()) << r.violations.front();
}

// ---- Step by step equals the whole stack ----------------------------------------------------

// Boxes dropped at random onto a 600-long, 100-deep strip (cells of 50 along x), so they overhang,
// bridge and touch side by side; random masses. The step-by-step check (partial LPs with held
// forces) must name as its first failing step exactly the first prefix whose whole stack, solved
// at once, is not in equilibrium.
TEST(StabilityCheck, StepsAgreeWithTheWholeStackAtEveryPrefix) {
  std::mt19937_64 rng(7);
  int failing_stacks = 0, balanced_prefixes = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Order o;
    for (int w = 2; w <= 4; ++w) {
      for (int h : {50, 100}) {
        for (double kg : {1.0, 8.0}) o.items.push_back(Item("b", {50 * w, 100, h}, kg, 40));
      }
    }
    o.level = StabilityLevel::kEquilibrium;
    o.lateral_g = trial % 2 == 0 ? 0.0 : 0.2;
    o.bin = {{600, 100, 5000}};
    const Instance in = Make(o);
    std::vector<Length> height(12, 0);
    std::vector<Put> puts;
    for (int k = 0; k < 20; ++k) {
      const int item = static_cast<int>(rng() % o.items.size());
      const Dims& d = o.items[item].size;
      const int cells = static_cast<int>(d[0] / 50);
      // Mostly where the cells under the box's middle are its highest (it may still tip by its
      // load), now and then anywhere.
      int x = 0;
      Length z = 0;
      for (int attempt = 0; attempt < 20; ++attempt) {
        x = static_cast<int>(rng() % (12 - cells + 1));
        z = 0;
        for (int c = x; c < x + cells; ++c) z = std::max(z, height[c]);
        const int mid = x + cells / 2;
        if (rng() % 8 == 0 || (height[mid] == z && (cells % 2 == 1 || height[mid - 1] == z))) {
          break;
        }
      }
      for (int c = x; c < x + cells; ++c) height[c] = z + d[2];
      puts.push_back({item, {50 * x, 0, z}});
    }
    auto equilibrium = [](const std::vector<std::string>& found) {
      return std::find_if(found.begin(), found.end(), [](const std::string& v) {
               return v.find("static equilibrium") != std::string::npos;
             }) == found.end();
    };
    const PackedBin all = Bin(in, puts);
    int first_failure = static_cast<int>(puts.size());
    for (const std::string& v : Check(in, all)) {
      const std::size_t at = v.find("static equilibrium");
      if (at == std::string::npos) continue;
      first_failure = std::stoi(v.substr(v.find(" at step ") + 9));
    }
    failing_stacks += first_failure < static_cast<int>(puts.size());
    balanced_prefixes += first_failure;
    for (int k = 0; k < static_cast<int>(puts.size()) && k <= first_failure; ++k) {
      // The prefix with every sequence 0: no steps, the whole stack in one LP per load case.
      PackedBin prefix = Bin(in, std::vector<Put>(puts.begin(), puts.begin() + k + 1));
      for (Placement& p : prefix.placements) p.sequence = 0;
      EXPECT_EQ(equilibrium(Check(in, prefix)), k < first_failure)
          << "trial " << trial << " prefix " << k << " first failing step " << first_failure;
    }
  }
  // The sample has both outcomes (seed 7: 28 of 30 stacks fail at some step, after about 9
  // balanced steps on average).
  EXPECT_GT(failing_stacks, 5);
  EXPECT_GT(balanced_prefixes, 100);
}

// ---- Units that cannot stand alone ---------------------------------------------------------

// A 100 x 100 x 400 box only upright (Rotation::kNone) tips alone at lateral_g 0.3; lying down
// (kAny) it stands. At kCom a 10-wide base cannot keep com_margin 6.
TEST(StabilityCheck, StandsAloneInEmptyBin) {
  Order o;
  o.items = {Item("tall", {100, 100, 400}, 20), Item("free", {100, 100, 400}, 20)};
  o.items[1].rotation = Rotation::kAny;
  o.level = StabilityLevel::kEquilibrium;
  o.lateral_g = 0.3;
  Instance in = Make(o);
  EXPECT_FALSE(StandsAloneInEmptyBin(in, StabilityMasses(in), 0));
  EXPECT_TRUE(StandsAloneInEmptyBin(in, StabilityMasses(in), 1));
  // In a tote it fills across, the walls hold it.
  o.bin = {{100, 100, 500}};
  o.bin.walls = true;
  in = Make(o);
  EXPECT_TRUE(StandsAloneInEmptyBin(in, StabilityMasses(in), 0));
  Order c;
  c.items = {Item("stick", {10, 100, 100}, 1)};
  c.level = StabilityLevel::kCom;
  c.com_margin = 6;
  in = Make(c);
  EXPECT_FALSE(StandsAloneInEmptyBin(in, StabilityMasses(in), 0));
  c.com_margin = 5;
  in = Make(c);
  EXPECT_TRUE(StandsAloneInEmptyBin(in, StabilityMasses(in), 0));
  c.level = StabilityLevel::kSupport;  // always
  c.com_margin = 50;
  in = Make(c);
  EXPECT_TRUE(StandsAloneInEmptyBin(in, StabilityMasses(in), 0));
}

// The volume lower bound leaves out units that cannot stand alone, which a plan must unpack.
TEST(StabilityCheck, LowerBoundCountsOnlyUnitsThatStandAlone) {
  Order o;
  o.items = {Item("tall", {100, 100, 400}, 20, 1), Item("cube", {100, 100, 100}, 20, 1)};
  o.level = StabilityLevel::kEquilibrium;
  o.lateral_g = 0.3;
  const Instance in = Make(o);
  Solution s;
  s.bins.resize(1);
  s.bins[0] = Bin(in, {{1, {0, 0, 0}}});
  s.bins[0].placements[0].load = 0;
  s.bins[0].placements[0].com_margin = 50;
  s.bins[0].cog = {50, 50, 50};
  s.unpacked = {{0, 1, "not in equilibrium alone"}};
  s.volume_lower_bound = 1;
  CheckReport r = CheckPlan(in, s);
  EXPECT_TRUE(r.ok()) << r.violations.front();
  // The tall box placed anyway fails at its step.
  s.bins[0] = Bin(in, {{1, {0, 0, 0}}, {0, {500, 500, 0}}});
  s.bins[0].placements[0].com_margin = 50;
  s.bins[0].placements[1].com_margin = 50;
  s.bins[0].cog = {(20 * 50 + 20 * 550) / 40.0, (20 * 50 + 20 * 550) / 40.0,
                   (20 * 50 + 20 * 200) / 40.0};
  s.unpacked.clear();
  r = CheckPlan(in, s);
  ASSERT_EQ(r.violations.size(), 1u);
  EXPECT_NE(r.violations[0].find("bin 0 placement 1: the stack is not in static equilibrium"),
            std::string::npos)
      << r.violations[0];
}

// ---- Cost ----------------------------------------------------------------------------------

// Cartons (item 0: 200 x 160 x 100, 10 kg) in brick bond on a 1200 x 800 pallet: odd layers
// shift by half a carton, with half cartons (item 1: 100 wide, 5 kg) at the ends, so every
// carton above the first layer rests on two.
Order Pallet(double lateral_g, Length width = 1200) {
  Order o;
  o.items = {Item("carton", {200, 160, 100}, 10, 200), Item("half", {100, 160, 100}, 5, 200)};
  o.level = StabilityLevel::kEquilibrium;
  o.lateral_g = lateral_g;
  o.bin = {{width, 800, 1500}};
  return o;
}
PackedBin BrickBond(const Instance& in, int units) {
  std::vector<Put> puts;
  for (int layer = 0; static_cast<int>(puts.size()) < units; ++layer) {
    std::vector<std::pair<int, Length>> row;  // item, x
    if (layer % 2 == 0) {
      for (int i = 0; i < 6; ++i) row.push_back({0, 200 * i});
    } else {
      row.push_back({1, 0});
      for (int i = 0; i < 5; ++i) row.push_back({0, 100 + 200 * i});
      row.push_back({1, 1100});
    }
    for (const auto& [item, x] : row) {
      for (int j = 0; j < 5 && static_cast<int>(puts.size()) < units; ++j) {
        puts.push_back({item, {x, 160 * j, 100 * layer}});
      }
    }
  }
  return Bin(in, puts);
}

TEST(StabilityCheck, TwoHundredUnitsAtEquilibrium) {
  for (double lateral_g : {0.0, 0.2}) {
    const Instance in = Make(Pallet(lateral_g));
    const PackedBin bin = BrickBond(in, 200);
    StabilityCheckStats stats;
    const auto start = std::chrono::steady_clock::now();
    const auto found = Check(in, bin, kFiguresUnchecked, &stats);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_TRUE(found.empty()) << Joined(found);
    EXPECT_EQ(stats.floor_steps, lateral_g > 0 ? 0 : 30);  // the first layer, gravity only
    EXPECT_EQ(stats.lp_solves + stats.floor_steps,
              (lateral_g > 0 ? 4 : 1) * 200 + stats.larger_set_solves + stats.whole_stack_solves);
    std::printf(
        "200 units, lateral_g %g: %.3f s (%.3f s in SolveLp), %lld LPs, %lld on a larger set, "
        "%lld on the whole stack, %lld floor steps without an LP\n",
        lateral_g, seconds, stats.lp_seconds, static_cast<long long>(stats.lp_solves),
        static_cast<long long>(stats.larger_set_solves),
        static_cast<long long>(stats.whole_stack_solves),
        static_cast<long long>(stats.floor_steps));
  }
}

// A carton added at the end of the second layer, half over the first layer's edge, fails at
// its step (the first 60 units stand).
TEST(StabilityCheck, BrickBondWithAnOverhangFailsAtItsStep) {
  const Instance in = Make(Pallet(0, 1400));
  PackedBin bin = BrickBond(in, 60);
  EXPECT_TRUE(Check(in, bin).empty());
  Placement p = bin.placements.back();
  ASSERT_EQ(p.position.z, 100);
  p.position.x = 1150;  // on [1000, 1200) of the first layer: contact 1150..1200, centre 1250
  p.sequence = 60;
  bin.placements.push_back(p);
  const auto found = Check(in, bin);
  ExpectMentions(found, "bin 0 placement 60: com_margin -50 ticks below the order's 0 at step 60");
  ExpectMentions(found,
                 "bin 0 placement 60: the stack is not in static equilibrium under "
                 "gravity at step 60");
}

}  // namespace
}  // namespace jp
