#include "core/check/checker.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include <gtest/gtest.h>

namespace jp {
namespace {

ItemType Item(std::string sku, Dims size, std::int64_t quantity, double weight, Rotation rotation) {
  return {std::move(sku), size, quantity, weight, rotation};
}

// These tests are about the rules beyond the stability figures (load, com_margin, cog), which
// their hand-built plans leave at 0: an infinite tolerance skips comparing those (the figures
// are tested in stability_check_test.cpp).
CheckReport CheckWithoutFigures(const Instance& instance, const Solution& solution) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return CheckPlan(instance, solution, CheckTolerances{kInf, kInf});
}

// The setters return an lvalue; Build() wants the builder as an rvalue.
Result<Instance> Finish(InstanceBuilder& builder) { return std::move(builder).Build(); }

// Items 0..5 = A, B, C, D, E, F. D never fits the 10^3 bin.
Instance MakeInstance(double min_support = 0.3, double max_weight = 100) {
  Result<Instance> in = Finish(InstanceBuilder()
                                   .SetBin({{10, 10, 10}, max_weight})
                                   .AddItem(Item("A", {4, 5, 6}, 2, 10, Rotation::kAny))
                                   .AddItem(Item("B", {10, 10, 2}, 1, 5, Rotation::kUpright))
                                   .AddItem(Item("C", {3, 3, 2}, 2, 1, Rotation::kNone))
                                   .AddItem(Item("D", {11, 1, 1}, 1, 1, Rotation::kNone))
                                   .AddItem(Item("E", {1, 2, 3}, 1, 0, Rotation::kUpright))
                                   .AddItem(Item("F", {1, 2, 3}, 1, 0, Rotation::kNone))
                                   .SetOptions({min_support, true}));
  EXPECT_TRUE(in.ok()) << in.status().ToString();
  return std::move(in).value();
}

Placement P(int item, std::int64_t unit, Point at, Dims size, int sequence, double support) {
  Placement p;
  p.item = item;
  p.unit = unit;
  p.position = at;
  p.size = size;
  p.sequence = sequence;
  p.support = support;
  return p;
}

// Bin 0: two A side by side (the second rotated, touching at x=4), B across both tops (40 % of
// its base rests on them), C on B. Bin 1: the other C, E turned upright-wise, F as given.
Solution ValidPlan() {
  Solution s;
  s.bins.resize(2);
  s.bins[0].placements = {
      P(0, 0, {0, 0, 0}, {4, 5, 6}, 0, 1.0), P(0, 1, {4, 0, 0}, {5, 4, 6}, 1, 1.0),
      P(1, 0, {0, 0, 6}, {10, 10, 2}, 2, 0.4), P(2, 0, {0, 0, 8}, {3, 3, 2}, 3, 1.0)};
  s.bins[1].placements = {P(2, 1, {0, 0, 0}, {3, 3, 2}, 0, 1.0),
                          P(4, 0, {3, 0, 0}, {2, 1, 3}, 1, 1.0),
                          P(5, 0, {5, 0, 0}, {1, 2, 3}, 2, 1.0)};
  s.unpacked = {{3, 1, "larger than the bin in every allowed rotation"}};
  s.volume_lower_bound = 1;  // (2*120 + 200 + 2*18 + 6 + 6) / 1000, D excluded
  s.top_down_buildable = true;
  return s;
}

std::string Joined(const CheckReport& r) {
  std::string all;
  for (const std::string& v : r.violations) all += v + "\n";
  return all;
}

// The report fails and some violation mentions `needle`.
void ExpectViolation(const CheckReport& r, const std::string& needle) {
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(
      std::any_of(r.violations.begin(), r.violations.end(),
                  [&](const std::string& v) { return v.find(needle) != std::string::npos; }))
      << "no violation mentions '" << needle << "' in:\n"
      << Joined(r);
}

void ExpectValid(const Instance& in, const Solution& s) {
  CheckReport r = CheckWithoutFigures(in, s);
  EXPECT_TRUE(r.ok()) << Joined(r);
}

TEST(CheckPlan, ValidPlanPasses) { ExpectValid(MakeInstance(), ValidPlan()); }

TEST(CheckPlan, OutOfBin) {
  Solution s = ValidPlan();
  s.bins[0].placements[3].position = {8, 0, 8};
  CheckReport r = CheckWithoutFigures(MakeInstance(), s);
  ExpectViolation(r, "bin 0 placement 3: at (8, 0, 8) size 3x3x2 is not inside the bin");
  ExpectViolation(r, "rests on 0.666666666667 of its base");  // a third hangs outside B
  s.bins[0].placements[3].position = {7, 0, 8};
  ExpectValid(MakeInstance(), s);
}

TEST(CheckPlan, NegativePositionIsOutOfBin) {
  Solution s = ValidPlan();
  s.bins[1].placements[2].position = {5, -1, 0};
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s), "not inside the bin");
}

TEST(CheckPlan, OverlapByOneTick) {
  Solution s = ValidPlan();
  s.bins[0].placements[1].position.x = 3;
  CheckReport r = CheckWithoutFigures(MakeInstance(), s);
  ExpectViolation(r, "bin 0 placement 1: overlaps bin 0 placement 0");
  EXPECT_EQ(r.violations.size(), 1u) << Joined(r);
}

// Locations are array positions in the plan, never sequences: the sequences below are
// shuffled against the array order so that confusing the two would show.
TEST(CheckPlan, ViolationsCarryArrayPositions) {
  Solution s = ValidPlan();
  std::swap(s.bins[1].placements[0], s.bins[1].placements[1]);  // sequences 1, 0, 2
  s.bins[1].placements[0].position.x = 2;                       // E now overlaps C#1
  s.bins[1].placements[2].support = 0.5;                        // F lies about its support
  s.volume_lower_bound = 3;
  CheckReport r = CheckWithoutFigures(MakeInstance(), s);
  ASSERT_EQ(r.found.size(), 3u) << Joined(r);
  ASSERT_EQ(r.violations.size(), 3u);
  EXPECT_FALSE(r.capped);
  const Violation& overlap = r.found[0];
  EXPECT_EQ(overlap.where.kind, PlanLocation::Kind::kPlacement);
  EXPECT_EQ(overlap.where.bin, 1u);
  EXPECT_EQ(overlap.where.index, 1u);
  EXPECT_EQ(overlap.message, "overlaps");
  ASSERT_TRUE(overlap.other.has_value());
  EXPECT_EQ(overlap.other->kind, PlanLocation::Kind::kPlacement);
  EXPECT_EQ(overlap.other->index, 0u);
  EXPECT_EQ(r.violations[0], "bin 1 placement 1: overlaps bin 1 placement 0");
  const Violation& support = r.found[1];
  EXPECT_EQ(support.where.kind, PlanLocation::Kind::kPlacement);
  EXPECT_EQ(support.where.bin, 1u);
  EXPECT_EQ(support.where.index, 2u);
  EXPECT_FALSE(support.other.has_value());
  EXPECT_EQ(r.found[2].where.kind, PlanLocation::Kind::kVolumeLowerBound);
  EXPECT_EQ(r.violations[2], "volume_lower_bound: is 3, expected 1");
}

TEST(CheckPlan, TouchingFacesAreFine) {
  // The valid plan touches side faces (A|A at x=4) and stacked faces (A/B at z=6, B/C at z=8);
  // add a box touching C's +x face on B's top, and one touching A's +y face on the floor.
  Result<Instance> in = Finish(InstanceBuilder()
                                   .SetBin({{10, 10, 10}, 1e9})
                                   .AddItem(Item("A", {4, 5, 6}, 2, 1, Rotation::kAny))
                                   .AddItem(Item("B", {10, 10, 2}, 1, 1, Rotation::kUpright))
                                   .AddItem(Item("C", {3, 3, 2}, 3, 1, Rotation::kAny))
                                   .SetOptions({0.0, true}));
  ASSERT_TRUE(in.ok());
  Solution s;
  s.bins.resize(1);
  s.bins[0].placements = {
      P(0, 0, {0, 0, 0}, {4, 5, 6}, 0, 1.0), P(0, 1, {4, 0, 0}, {5, 4, 6}, 1, 1.0),
      P(2, 0, {0, 5, 0}, {3, 3, 2}, 2, 1.0), P(1, 0, {0, 0, 6}, {10, 10, 2}, 3, 0.4),
      P(2, 1, {0, 0, 8}, {3, 3, 2}, 4, 1.0), P(2, 2, {3, 0, 8}, {3, 3, 2}, 5, 1.0)};
  s.volume_lower_bound = 1;
  ExpectValid(*in, s);
}

TEST(CheckPlan, WrongRotationForUpright) {
  Solution s = ValidPlan();
  s.bins[1].placements[1].size = {1, 3, 2};  // E may only turn about z
  CheckReport r = CheckWithoutFigures(MakeInstance(), s);
  ExpectViolation(r, "bin 1 placement 1: has size 1x3x2, not an allowed rotation of sku E's 1x2x3");
  EXPECT_EQ(r.violations.size(), 1u) << Joined(r);
}

TEST(CheckPlan, WrongRotationForNone) {
  Solution s = ValidPlan();
  s.bins[1].placements[2].size = {2, 1, 3};  // F may not turn at all
  CheckReport r = CheckWithoutFigures(MakeInstance(), s);
  ExpectViolation(r, "bin 1 placement 2: has size 2x1x3, not an allowed rotation");
  EXPECT_EQ(r.violations.size(), 1u) << Joined(r);
}

// allowed_vertical ["x"]: the 1 x 2 x 3 item stands on its y-z face only (x vertical).
TEST(CheckPlan, ForbiddenVerticalAxisIsRejected) {
  ItemType post = Item("P", {1, 2, 3}, 1, 0, Rotation::kAny);
  post.allowed_vertical = 0b001;
  Result<Instance> in = Finish(InstanceBuilder().SetBin({{10, 10, 10}, 100}).AddItem(post));
  ASSERT_TRUE(in.ok()) << in.status().ToString();
  Solution s;
  s.bins.resize(1);
  s.volume_lower_bound = 1;
  for (Dims allowed : {Dims{2, 3, 1}, Dims{3, 2, 1}}) {
    s.bins[0].placements = {P(0, 0, {0, 0, 0}, allowed, 0, 1.0)};
    ExpectValid(*in, s);
  }
  s.bins[0].placements = {P(0, 0, {0, 0, 0}, {1, 2, 3}, 0, 1.0)};  // z vertical: forbidden
  CheckReport r = CheckWithoutFigures(*in, s);
  ExpectViolation(r, "bin 0 placement 0: has size 1x2x3, not an allowed rotation of sku P's 1x2x3");
  EXPECT_EQ(r.violations.size(), 1u) << Joined(r);
}

TEST(CheckPlan, SizeThatIsNoPermutation) {
  Solution s = ValidPlan();
  s.bins[1].placements[0].size = {3, 2, 2};  // C shrunk
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s),
                  "not an allowed rotation of sku C's 3x3x2");
}

TEST(CheckPlan, DuplicateUnit) {
  Solution s = ValidPlan();
  s.bins[1].placements[0].unit = 0;  // C#0 again, C#1 nowhere
  CheckReport r = CheckWithoutFigures(MakeInstance(), s);
  ExpectViolation(r, "bin 1 placement 0: places sku C unit 0 again, as bin 0 placement 3 does");
  ExpectViolation(r, "item line 2: sku C has quantity 2 but 1 placed and 0 unpacked");
  s.bins[1].placements[0].unit = 1;
  ExpectValid(MakeInstance(), s);
}

TEST(CheckPlan, MissingUnit) {
  Solution s = ValidPlan();
  s.bins[1].placements.pop_back();  // F
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s),
                  "item line 5: sku F has quantity 1 but 0 placed and 0 unpacked");
  s.unpacked.push_back({5, 1, "test"});
  ExpectValid(MakeInstance(), s);
}

TEST(CheckPlan, UnpackedCountedTwice) {
  Solution s = ValidPlan();
  s.unpacked.push_back({5, 1, "also placed"});
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s),
                  "sku F has quantity 1 but 1 placed and 1 unpacked");
}

TEST(CheckPlan, UnitOutOfRangeAndBadItemIndex) {
  Solution s = ValidPlan();
  s.bins[1].placements[0].unit = 2;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s),
                  "bin 1 placement 0: sku C has unit 2, outside [0, 2)");
  s = ValidPlan();
  s.bins[1].placements[2].item = 6;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s),
                  "bin 1 placement 2: names item index 6, which the order does not have");
  s = ValidPlan();
  s.unpacked[0].item = -1;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s),
                  "unpacked entry 0: names item index -1, which");
  s = ValidPlan();
  s.unpacked[0].quantity = 0;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s), "unpacked entry 0: sku D has quantity 0");
}

TEST(CheckPlan, Overweight) {
  Solution s = ValidPlan();  // bin 0 weighs 10 + 10 + 5 + 1
  ExpectViolation(CheckWithoutFigures(MakeInstance(0.3, 25), s),
                  "bin 0: weighs 26, over max_weight 25");
  // Move C#0 to bin 1: bin 0 then weighs exactly 25.
  Placement c = s.bins[0].placements.back();
  s.bins[0].placements.pop_back();
  c.position = {0, 3, 0};
  c.sequence = 3;
  s.bins[1].placements.push_back(c);
  ExpectValid(MakeInstance(0.3, 25), s);
}

TEST(CheckPlan, WeightWithinRelativeTolerance) {
  Result<Instance> in = Finish(InstanceBuilder()
                                   .SetBin({{10, 10, 10}, 0.3})
                                   .AddItem(Item("W", {1, 1, 1}, 3, 0.1, Rotation::kAny))
                                   .SetOptions({0.0, true}));
  ASSERT_TRUE(in.ok());
  Solution s;  // 0.1 + 0.1 + 0.1 > 0.3 in doubles, by one ulp
  s.bins.resize(1);
  for (int u = 0; u < 3; ++u) s.bins[0].placements.push_back(P(0, u, {u, 0, 0}, {1, 1, 1}, u, 1.0));
  s.volume_lower_bound = 1;
  ExpectValid(*in, s);
}

TEST(CheckPlan, SupportLie) {
  Solution s = ValidPlan();
  s.bins[0].placements[2].support = 1.0;
  CheckReport r = CheckWithoutFigures(MakeInstance(), s);
  ExpectViolation(r, "bin 0 placement 2: declares support 1 but rests on 0.4 of its base");
  EXPECT_EQ(r.violations.size(), 1u) << Joined(r);
  s.bins[0].placements[2].support = 0.4 + 1e-12;  // rounding is fine
  ExpectValid(MakeInstance(), s);
}

TEST(CheckPlan, InsufficientSupport) {
  CheckReport r = CheckWithoutFigures(MakeInstance(0.5), ValidPlan());
  ExpectViolation(r, "bin 0 placement 2: rests on 0.4 of its base, below min_support 0.5");
  EXPECT_EQ(r.violations.size(), 1u) << Joined(r);
  ExpectValid(MakeInstance(0.4), ValidPlan());  // exactly enough
}

TEST(CheckPlan, SequenceNotAPermutation) {
  Solution s = ValidPlan();
  s.bins[1].placements[1].sequence = 0;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s),
                  "bin 1 placement 1: has sequence 0, as bin 1 placement 0 does");
  s = ValidPlan();
  s.bins[1].placements[2].sequence = 3;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s),
                  "bin 1 placement 2: has sequence 3, outside [0, 3)");
  s.bins[1].placements[2].sequence = 2;
  ExpectValid(MakeInstance(), s);
}

TEST(CheckPlan, UnbuildableSequence) {
  Solution s = ValidPlan();
  s.bins[0].placements[2].sequence = 3;  // B after C, which rests on it
  s.bins[0].placements[3].sequence = 2;
  CheckReport r = CheckWithoutFigures(MakeInstance(), s);
  ExpectViolation(r,
                  "bin 0 placement 3: has sequence 2 but lies above bin 0 placement 2 (sequence "
                  "3): not buildable from above");
  EXPECT_EQ(r.violations.size(), 1u) << Joined(r);
}

TEST(CheckPlan, UnbuildableAcrossAGap) {
  // The upper item hangs over a lower one without touching it: still must come after it.
  Solution s = ValidPlan();
  s.bins[1].placements[0].position = {0, 0, 0};  // C#1 on the floor
  s.bins[1].placements[1].position = {3, 0, 0};  // E, 3 high, beside it
  s.bins[1].placements[1].size = {2, 1, 3};
  s.bins[1].placements[2].position = {4, 1, 3};  // F floats beside E's footprint (y >= 1)
  s.bins[1].placements[2].support = 0;
  CheckReport r = CheckWithoutFigures(MakeInstance(0.0), s);
  EXPECT_TRUE(r.ok()) << Joined(r);              // no footprint overlap: any order is buildable
  s.bins[1].placements[2].position = {3, 0, 4};  // F floats 1 above E, over part of it
  s.bins[1].placements[1].sequence = 2;
  s.bins[1].placements[2].sequence = 1;
  ExpectViolation(CheckWithoutFigures(MakeInstance(0.0), s), "not buildable from above");
}

TEST(CheckPlan, WrongLowerBound) {
  Solution s = ValidPlan();
  s.volume_lower_bound = 2;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s), "volume_lower_bound: is 2, expected 1");
  s.volume_lower_bound = 0;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s), "volume_lower_bound: is 0, expected 1");
}

TEST(CheckPlan, LowerBoundSkipsUnitsTooHeavyForTheBin) {
  Result<Instance> in = Finish(InstanceBuilder()
                                   .SetBin({{10, 10, 10}, 5})
                                   .AddItem(Item("H", {10, 10, 10}, 3, 6, Rotation::kAny)));
  ASSERT_TRUE(in.ok());
  Solution s;
  s.unpacked = {{0, 3, "heavier than the bin's max_weight"}};
  s.volume_lower_bound = 0;
  ExpectValid(*in, s);
}

TEST(CheckPlan, DeclaredUnbuildable) {
  Solution s = ValidPlan();
  s.top_down_buildable = false;
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s), "not buildable from above");
}

TEST(CheckPlan, EmptyBin) {
  Solution s = ValidPlan();
  s.bins.emplace_back();
  ExpectViolation(CheckWithoutFigures(MakeInstance(), s), "bin 2: holds no placements");
}

TEST(CheckPlan, ReportIsCapped) {
  Result<Instance> in = Finish(InstanceBuilder()
                                   .SetBin({{10, 10, 10}, 1e9})
                                   .AddItem(Item("S", {1, 1, 1}, 50, 0, Rotation::kAny)));
  ASSERT_TRUE(in.ok());
  Solution s;
  s.bins.resize(1);
  for (int u = 0; u < 50; ++u)
    s.bins[0].placements.push_back(P(0, u, {0, 0, 0}, {1, 1, 1}, u, 1.0));
  s.volume_lower_bound = 1;
  CheckReport r = CheckWithoutFigures(*in, s);
  EXPECT_EQ(r.violations.size(), 100u);
  EXPECT_EQ(r.found.size(), 100u);
  EXPECT_TRUE(r.capped);
  EXPECT_NE(r.violations.back().find("capped"), std::string::npos);
}

// Support recomputation, on a bin of its own.
class SupportTest : public ::testing::Test {
 protected:
  SupportTest() {
    Result<Instance> in = Finish(InstanceBuilder()
                                     .SetBin({{10, 10, 10}, 1e9})
                                     .AddItem(Item("X", {4, 10, 5}, 2, 0, Rotation::kNone))
                                     .AddItem(Item("Z", {2, 10, 3}, 1, 0, Rotation::kNone))
                                     .AddItem(Item("T", {10, 10, 1}, 1, 0, Rotation::kNone))
                                     .SetOptions({0.0, true}));
    EXPECT_TRUE(in.ok());
    instance_ = std::move(in).value();
    plan_.bins.resize(1);
    plan_.volume_lower_bound = 1;
  }
  Instance instance_;
  Solution plan_;
};

TEST_F(SupportTest, FloorIsFullSupport) {
  plan_.bins[0].placements = {P(0, 0, {6, 0, 0}, {4, 10, 5}, 0, 1.0)};
  plan_.unpacked = {{0, 1, "t"}, {1, 1, "t"}, {2, 1, "t"}};
  ExpectValid(instance_, plan_);
  plan_.bins[0].placements[0].support = 0.9;
  ExpectViolation(CheckWithoutFigures(instance_, plan_),
                  "declares support 0.9 but rests on 1 of its base");
}

TEST_F(SupportTest, PartialSupportFromTwoItems) {
  // T rests on both X tops (x in [0,4) and [6,10)); the middle 2 of 10 hang free.
  plan_.bins[0].placements = {P(0, 0, {0, 0, 0}, {4, 10, 5}, 0, 1.0),
                              P(0, 1, {6, 0, 0}, {4, 10, 5}, 1, 1.0),
                              P(2, 0, {0, 0, 5}, {10, 10, 1}, 2, 0.8)};
  plan_.unpacked = {{1, 1, "t"}};
  ExpectValid(instance_, plan_);
}

TEST_F(SupportTest, TallerNeighbourTopDoesNotSupportAnItemBeside) {
  // Z (3 high) stands in the gap below T: T rests on the X tops at z=5 only, not on Z's top at 3.
  plan_.bins[0].placements = {
      P(0, 0, {0, 0, 0}, {4, 10, 5}, 0, 1.0), P(0, 1, {6, 0, 0}, {4, 10, 5}, 1, 1.0),
      P(1, 0, {4, 0, 0}, {2, 10, 3}, 2, 1.0), P(2, 0, {0, 0, 5}, {10, 10, 1}, 3, 0.8)};
  ExpectValid(instance_, plan_);
  // X#1 rests half on Z's top at z=3, pushed against X#0 whose top (5) is higher: only Z counts.
  plan_.bins[0].placements = {P(0, 0, {0, 0, 0}, {4, 10, 5}, 0, 1.0),
                              P(1, 0, {4, 0, 0}, {2, 10, 3}, 1, 1.0),
                              P(0, 1, {4, 0, 3}, {4, 10, 5}, 2, 0.5)};
  plan_.unpacked = {{2, 1, "t"}};
  ExpectValid(instance_, plan_);
  plan_.bins[0].placements[2].support = 1.0;
  ExpectViolation(CheckWithoutFigures(instance_, plan_),
                  "declares support 1 but rests on 0.5 of its base");
}

TEST_F(SupportTest, EdgeContactIsNoSupport) {
  // X#1 at z=5 touches X#0's top only along the line x=4: zero area.
  plan_.bins[0].placements = {P(0, 0, {0, 0, 0}, {4, 10, 5}, 0, 1.0),
                              P(0, 1, {4, 0, 5}, {4, 10, 5}, 1, 0.0)};
  plan_.unpacked = {{1, 1, "t"}, {2, 1, "t"}};
  ExpectValid(instance_, plan_);
}

// A pallet 10 x 10 with overhang 2 along x and 3 along y per side: units may lie in
// [-2, 12) x [-3, 13), and only the deck [0, 10) x [0, 10) carries weight.
class PalletTest : public ::testing::Test {
 protected:
  PalletTest() {
    BinType pallet{{10, 10, 10}, 1e9};
    pallet.overhang = {2, 3};
    Result<Instance> in = Finish(InstanceBuilder()
                                     .SetBin(pallet)
                                     .AddItem(Item("X", {4, 10, 5}, 2, 0, Rotation::kNone))
                                     .SetOptions({0.4, true}));
    EXPECT_TRUE(in.ok());
    instance_ = std::move(in).value();
    plan_.bins.resize(1);
    plan_.volume_lower_bound = 1;
  }
  Instance instance_;
  Solution plan_;
};

TEST_F(PalletTest, OverhangWithinTheAllowanceSupportedOnlyOverTheDeck) {
  // X at x = -2 overhangs by 2 of its 4: half its base is on the deck. The second X, on its top
  // and overhanging y by 3 at the far side, rests on the first over x in [-2, 2), y in [3, 10).
  plan_.bins[0].placements = {P(0, 0, {-2, 0, 0}, {4, 10, 5}, 0, 0.5),
                              P(0, 1, {-2, 3, 5}, {4, 10, 5}, 1, 0.7)};
  ExpectValid(instance_, plan_);
  plan_.bins[0].placements[0].support = 1.0;  // the whole base would be a bin's answer
  ExpectViolation(CheckWithoutFigures(instance_, plan_),
                  "bin 0 placement 0: declares support 1 but rests on 0.5 of its base");
}

TEST_F(PalletTest, BeyondTheAllowanceIsOutside) {
  plan_.bins[0].placements = {P(0, 0, {-3, 0, 0}, {4, 10, 5}, 0, 0.25)};
  plan_.unpacked = {{0, 1, "t"}};
  ExpectViolation(CheckWithoutFigures(instance_, plan_),
                  "bin 0 placement 0: at (-3, 0, 0) size 4x10x5 is not inside the pallet "
                  "10x10x10 with overhang 2, 3 per side");
  plan_.bins[0].placements[0].position = {8, 4, 0};  // y in [4, 14): 4 over, allowance 3
  plan_.bins[0].placements[0].support = 0.6;
  ExpectViolation(CheckWithoutFigures(instance_, plan_), "is not inside the pallet");
  plan_.bins[0].placements[0].position = {8, 0, 0};  // x in [8, 12): at the limit
  plan_.bins[0].placements[0].support = 0.5;
  ExpectValid(instance_, plan_);
}

TEST_F(PalletTest, MinSupportCountsOnlyTheDeck) {
  // A corner, x in [-2, 2) and y in [-3, 7): 2 x 7 = 14 of its 40 on the deck, 0.35 < 0.4.
  plan_.bins[0].placements = {P(0, 0, {-2, -3, 0}, {4, 10, 5}, 0, 0.35)};
  plan_.unpacked = {{0, 1, "t"}};
  const CheckReport r = CheckWithoutFigures(instance_, plan_);
  ExpectViolation(r, "bin 0 placement 0: rests on 0.35 of its base, below min_support 0.4");
  EXPECT_EQ(r.violations.size(), 1u) << Joined(r);
}

TEST(CheckPlan, TenThousandItemsInOneBinQuickly) {
  // 16 layers of a 25 x 25 grid of touching 40 x 40 x 10 boxes fill the bin exactly.
  Result<Instance> in = Finish(InstanceBuilder()
                                   .SetBin({{1000, 1000, 160}, 1e9})
                                   .AddItem(Item("G", {40, 40, 10}, 10000, 1, Rotation::kNone)));
  ASSERT_TRUE(in.ok());
  Solution s;
  s.bins.resize(1);
  int k = 0;
  for (int layer = 0; layer < 16; ++layer) {
    for (int i = 0; i < 25; ++i) {
      for (int j = 0; j < 25; ++j, ++k) {
        s.bins[0].placements.push_back(P(0, k, {40 * i, 40 * j, 10 * layer}, {40, 40, 10}, k, 1.0));
      }
    }
  }
  s.volume_lower_bound = 1;
  const auto start = std::chrono::steady_clock::now();
  CheckReport r = CheckWithoutFigures(*in, s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(r.ok()) << Joined(r);
#ifdef NDEBUG
  EXPECT_LT(seconds, 1.0);
#else
  EXPECT_LT(seconds, 10.0);  // unoptimised build
#endif
}

// Planning buffer: two 20 x 20 units with options.buffer 0.1 own 22 x 22 reservations (margin
// ceil(0.1 x 20) = 2, the unit at offset 1); at x = 1 and x = 23 the reservations [0, 22) and
// [22, 44) touch, at x = 22 the second reservation [21, 43) overlaps the first.
TEST(CheckBuffer, ReportsUnitsCloserThanTheBufferAllows) {
  for (const Length second_x : {Length{23}, Length{22}}) {
    Result<Instance> in = Finish(InstanceBuilder()
                                     .SetBin({{50, 30, 20}})
                                     .AddItem(Item("a", {20, 20, 10}, 2, 0, Rotation::kNone))
                                     .SetOptions({.min_support = 0, .buffer = 0.1}));
    ASSERT_TRUE(in.ok()) << in.status().ToString();
    Solution s;
    s.bins.resize(1);
    s.bins[0].placements = {P(0, 0, {1, 1, 0}, {20, 20, 10}, 0, 1.0),
                            P(0, 1, {second_x, 1, 0}, {20, 20, 10}, 1, 1.0)};
    s.volume_lower_bound = 1;
    const CheckReport report = CheckWithoutFigures(*in, s);
    if (second_x == 23) {
      EXPECT_TRUE(report.ok()) << report.violations[0];
    } else {
      ASSERT_EQ(report.found.size(), 1u);
      EXPECT_NE(report.violations[0].find("closer than options.buffer 0.1"), std::string::npos)
          << report.violations[0];
      EXPECT_EQ(report.found[0].where.index, 1u);
      ASSERT_TRUE(report.found[0].other.has_value());
      EXPECT_EQ(report.found[0].other->index, 0u);
    }
  }
}

// Reservations do not grow in z: a unit on top of another is not a buffer violation.
TEST(CheckBuffer, StackedUnitsDoNotViolateIt) {
  Result<Instance> in = Finish(InstanceBuilder()
                                   .SetBin({{50, 30, 20}})
                                   .AddItem(Item("a", {20, 20, 10}, 2, 0, Rotation::kNone))
                                   .SetOptions({.min_support = 0, .buffer = 0.1}));
  ASSERT_TRUE(in.ok());
  Solution s;
  s.bins.resize(1);
  s.bins[0].placements = {P(0, 0, {1, 1, 0}, {20, 20, 10}, 0, 1.0),
                          P(0, 1, {1, 1, 10}, {20, 20, 10}, 1, 1.0)};
  s.volume_lower_bound = 1;
  EXPECT_TRUE(CheckWithoutFigures(*in, s).ok());
}

}  // namespace
}  // namespace jp
