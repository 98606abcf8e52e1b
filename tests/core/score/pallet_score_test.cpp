#include "core/score/pallet_score.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jp {
namespace {

using Side = ScoreValueFunction::Side;

struct PalletSpec {
  Dims size{10, 10, 10};
  std::array<Length, 2> overhang{0, 0};
  double max_weight = 100;
};

// Item i: a 1-kg unit type of the given size (quantity 10) unless weights says otherwise.
Instance MakePallet(const PalletSpec& spec, const std::vector<Dims>& sizes,
                    std::vector<double> weights = {}, std::int64_t quantity = 10) {
  InstanceBuilder builder;
  BinType bin{spec.size, spec.max_weight};
  bin.kind = BinKind::kPallet;
  bin.overhang = spec.overhang;
  builder.SetBin(bin);
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    builder.AddItem(ItemType{"sku" + std::to_string(i), sizes[i], quantity,
                             i < weights.size() ? weights[i] : 1.0, Rotation::kUpright});
  }
  Result<Instance> instance = std::move(builder).Build();
  EXPECT_TRUE(instance.ok()) << instance.status().ToString();
  return std::move(instance).value();
}

// A placement of item `item` at (x, y, z), sized as the item, with PackSequence seq + 1.
Placement At(const Instance& in, int item, Length x, Length y, Length z, int seq) {
  Placement p;
  p.item = item;
  p.position = {x, y, z};
  p.size = in.items()[item].size;
  p.sequence = seq;
  return p;
}

PackedBin Bin(std::vector<Placement> placements) { return {std::move(placements), {}}; }

std::vector<std::string> Kinds(const PalletScore& s) {
  std::vector<std::string> kinds;
  for (const ScoreError& e : s.error_list) kinds.push_back(e.kind);
  return kinds;
}

TEST(ScoreValueFunction, Config1Shapes) {
  const ScoreConfig c;
  // overhang: plus side, best 0, taper 10 ticks
  EXPECT_DOUBLE_EQ(c.overhang(-3), 1);
  EXPECT_DOUBLE_EQ(c.overhang(0), 1);
  EXPECT_DOUBLE_EQ(c.overhang(5), 0.5);
  EXPECT_DOUBLE_EQ(c.overhang(10), 0);
  EXPECT_DOUBLE_EQ(c.overhang(30), 0);
  // connections below: minus side, best 3, taper 3 -> min(1, c / 3)
  EXPECT_DOUBLE_EQ(c.connections_below(0), 0);
  EXPECT_DOUBLE_EQ(c.connections_below(1.5), 0.5);
  EXPECT_DOUBLE_EQ(c.connections_below(3), 1);
  EXPECT_DOUBLE_EQ(c.connections_below(4), 1);
  // cog offset: both sides, mesa [0.95, 1.05], taper 1
  EXPECT_DOUBLE_EQ(c.cog_offset(1), 1);
  EXPECT_DOUBLE_EQ(c.cog_offset(0.95), 1);
  EXPECT_NEAR(c.cog_offset(0.9), 0.95, 1e-12);
  EXPECT_NEAR(c.cog_offset(0.5), 0.55, 1e-12);
  EXPECT_DOUBLE_EQ(c.cog_offset(-0.5), 0);
  EXPECT_NEAR(c.cog_offset(1.1), 0.95, 1e-12);
  // A zero taper is a step.
  const ScoreValueFunction step{2, 0, 0, Side::kMinus};
  EXPECT_DOUBLE_EQ(step(1.9), 0);
  EXPECT_DOUBLE_EQ(step(2), 1);
}

// One box filling the deck: every term 1 except connections below (1 box -> 1/3).
TEST(ScorePallet, OneBoxFillingTheDeck) {
  const Instance in = MakePallet({}, {{10, 10, 5}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0)}), 0);
  EXPECT_EQ(s.errors, 0);
  EXPECT_EQ(s.boxes, 1);
  EXPECT_DOUBLE_EQ(s.right_stuff, 1);
  EXPECT_DOUBLE_EQ(s.overhang_raw, 0);
  EXPECT_DOUBLE_EQ(s.overhang, 1);
  EXPECT_DOUBLE_EQ(s.volume_density, 1);
  EXPECT_DOUBLE_EQ(s.overlap_fraction, 1);
  EXPECT_DOUBLE_EQ(s.connections_below_raw, 1);
  EXPECT_NEAR(s.connections_below, 1.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(s.cog_inverse_relative_height, 1);
  EXPECT_DOUBLE_EQ(s.cog_relative_offset_raw, 1);
  EXPECT_DOUBLE_EQ(s.cog_relative_offset, 1);
  EXPECT_DOUBLE_EQ(s.height, 5);
  EXPECT_DOUBLE_EQ(s.weight, 1);
  EXPECT_DOUBLE_EQ(s.cog[2], 2.5);
  EXPECT_NEAR(s.score, 100 * (5 + 1.0 / 3) / 6, 1e-9);
}

// A 5x5x4 box on a corner of a full 10x10x4 layer: density 500 / 800, CoG at z 4, x = y =
// 3.75 (offset -0.25 of the half sizes), so o = 0.75 -> 0.8 and the height term 0.625 x 8 / 8.
TEST(ScorePallet, DensityCogHeightAndOffset) {
  const Instance in = MakePallet({}, {{10, 10, 4}, {5, 5, 4}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 1, 0, 0, 4, 1)}), 0);
  EXPECT_EQ(s.errors, 0);
  EXPECT_DOUBLE_EQ(s.height, 8);
  EXPECT_DOUBLE_EQ(s.volume_density, 0.625);
  EXPECT_DOUBLE_EQ(s.cog[0], 3.75);
  EXPECT_DOUBLE_EQ(s.cog[1], 3.75);
  EXPECT_DOUBLE_EQ(s.cog[2], 4);
  EXPECT_DOUBLE_EQ(s.cog_offset[0], -0.25);
  EXPECT_DOUBLE_EQ(s.cog_offset[1], -0.25);
  EXPECT_DOUBLE_EQ(s.cog_inverse_relative_height, 0.625);
  EXPECT_DOUBLE_EQ(s.cog_relative_offset_raw, 0.75);
  EXPECT_NEAR(s.cog_relative_offset, 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(s.overlap_fraction, 1);
  EXPECT_DOUBLE_EQ(s.connections_below_raw, 1);
  EXPECT_NEAR(s.score, 100 * (1 + 0.625 + 1 + 1.0 / 3 + 0.625 + 0.8) / 6, 1e-9);
}

// Connections: a box on two boxes counts 2, one on the deck 1: (1 + 1 + 1 + 2) / 4.
TEST(ScorePallet, ConnectionsBelowCountsSupportingBoxes) {
  const Instance in = MakePallet({}, {{10, 10, 4}, {5, 10, 4}, {10, 10, 2}});
  const PalletScore s = ScorePallet(in,
                                    Bin({At(in, 0, 0, 0, 0, 0), At(in, 1, 0, 0, 4, 1),
                                         At(in, 1, 5, 0, 4, 2), At(in, 2, 0, 0, 8, 3)}),
                                    0);
  EXPECT_EQ(s.errors, 0);
  EXPECT_DOUBLE_EQ(s.connections_below_raw, 1.25);
  EXPECT_NEAR(s.connections_below, 1.25 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(s.overlap_fraction, 1);
  EXPECT_DOUBLE_EQ(s.volume_density, 1);
}

// Weights pull the CoG: 3 kg at x in [0, 5), 1 kg at [5, 10) -> x = (3 x 2.5 + 7.5) / 4.
TEST(ScorePallet, CogIsMassWeighted) {
  const Instance in = MakePallet({}, {{5, 10, 2}, {5, 10, 2}}, {3, 1});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 1, 5, 0, 0, 1)}), 0);
  EXPECT_DOUBLE_EQ(s.weight, 4);
  EXPECT_DOUBLE_EQ(s.cog[0], 3.75);
  EXPECT_DOUBLE_EQ(s.cog_offset[0], -0.25);
  EXPECT_DOUBLE_EQ(s.cog_offset[1], 0);
}

// Without any weights the CoG is the volume's.
TEST(ScorePallet, WeightlessUnitsAreWeighedByVolume) {
  const Instance in = MakePallet({}, {{5, 10, 2}, {5, 10, 6}}, {0, 0});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 1, 5, 0, 0, 1)}), 0);
  EXPECT_DOUBLE_EQ(s.weight, 0);
  EXPECT_DOUBLE_EQ(s.cog[0], (100 * 2.5 + 300 * 7.5) / 400);
  EXPECT_DOUBLE_EQ(s.cog[2], (100 * 1.0 + 300 * 3.0) / 400);
}

// An allowed overhang of 1 on both x sides: raw 1 -> 0.9, the base grows to 12 x 10, and only
// the deck (10 of 12) supports the box.
TEST(ScorePallet, AllowedOverhangIsScoredNotAnError) {
  const Instance in = MakePallet({.overhang = {2, 0}}, {{12, 10, 1}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, -1, 0, 0, 0)}), 0);
  EXPECT_EQ(s.errors, 0);
  EXPECT_DOUBLE_EQ(s.overhang_raw, 1);
  EXPECT_NEAR(s.overhang, 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(s.volume_density, 1);
  EXPECT_NEAR(s.overlap_fraction, 100.0 / 120, 1e-12);
}

// A box inside the deck with gaps: the largest protrusion is negative (the scorer's underhang).
TEST(ScorePallet, UnderhangIsNegative) {
  const Instance in = MakePallet({}, {{6, 6, 1}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 1, 2, 0, 0)}), 0);
  EXPECT_DOUBLE_EQ(s.overhang_raw, -1);  // +x: 7 - 10, -x: -1, +y: -2, -y: -2
  EXPECT_DOUBLE_EQ(s.overhang, 1);
}

TEST(ScorePallet, OverhangBeyondTheAllowedIsAnErrorPerSide) {
  const Instance in = MakePallet({.overhang = {0, 0}}, {{12, 12, 1}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, -1, -1, 0, 0)}), 0);
  EXPECT_EQ(s.errors, 4);
  EXPECT_EQ(Kinds(s), (std::vector<std::string>(4, "overhang")));
  EXPECT_DOUBLE_EQ(s.right_stuff, 0);  // max(0, (1 - 4) / 1)
  EXPECT_DOUBLE_EQ(s.score, 0);
}

// 30 % of the top box's base rests on the box below: under 40 %, an error; the mean overlap is
// (1 + 0.3) / 2, rightStuff (2 - 1) / 2.
TEST(ScorePallet, SupportUnderFortyPercentIsAnError) {
  const Instance in = MakePallet({.overhang = {10, 10}}, {{10, 10, 2}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 0, 7, 0, 2, 1)}), 0);
  EXPECT_EQ(Kinds(s), std::vector<std::string>{"support"});
  EXPECT_EQ(s.error_list[0].box, 1);
  EXPECT_NEAR(s.overlap_fraction, 0.65, 1e-12);
  EXPECT_DOUBLE_EQ(s.right_stuff, 0.5);
  // 40 % is enough.
  const PalletScore ok = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 0, 6, 0, 2, 1)}), 0);
  EXPECT_EQ(ok.errors, 0);
}

TEST(ScorePallet, FloatingBoxHasNoSupport) {
  const Instance in = MakePallet({}, {{10, 10, 2}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 3, 0)}), 0);
  EXPECT_EQ(Kinds(s), std::vector<std::string>{"support"});
  EXPECT_DOUBLE_EQ(s.overlap_fraction, 0);
  EXPECT_DOUBLE_EQ(s.connections_below_raw, 0);
}

TEST(ScorePallet, RestingOnALaterBoxIsAnError) {
  const Instance in = MakePallet({}, {{10, 10, 2}});
  // Listed and sequenced top first.
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 2, 0), At(in, 0, 0, 0, 0, 1)}), 0);
  EXPECT_EQ(Kinds(s), std::vector<std::string>{"rests_on_later"});
  EXPECT_EQ(s.error_list[0].box, 0);
  EXPECT_DOUBLE_EQ(s.overlap_fraction, 1);  // still supported
}

TEST(ScorePallet, IntersectingAnEarlierBoxIsAnErrorTouchingIsNot) {
  const Instance in = MakePallet({}, {{5, 5, 2}});
  const PalletScore touching =
      ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 0, 5, 0, 0, 1)}), 0);
  EXPECT_EQ(touching.errors, 0);
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 0, 4, 0, 0, 1)}), 0);
  EXPECT_EQ(Kinds(s), std::vector<std::string>{"intersects"});
  EXPECT_EQ(s.error_list[0].box, 1);  // the later of the two
}

TEST(ScorePallet, BelowTheDeckIntersectsThePallet) {
  const Instance in = MakePallet({}, {{5, 5, 2}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, -1, 0)}), 0);
  EXPECT_EQ(Kinds(s), (std::vector<std::string>{"support", "intersects"}));
}

TEST(ScorePallet, PackSequenceMustBeConsecutiveFromOne) {
  const Instance in = MakePallet({}, {{5, 5, 2}});
  const PalletScore gap = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 0, 5, 0, 0, 2)}), 0);
  EXPECT_EQ(Kinds(gap), std::vector<std::string>{"sequence"});
  EXPECT_EQ(gap.error_list[0].box, 1);
  const PalletScore late = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 1), At(in, 0, 5, 0, 0, 2)}), 0);
  EXPECT_EQ(Kinds(late), std::vector<std::string>{"sequence"});
  EXPECT_EQ(late.error_list[0].box, 0);
}

TEST(ScorePallet, MoreCopiesThanOrderedAreUnordered) {
  const Instance in = MakePallet({}, {{5, 5, 2}}, {}, /*quantity=*/1);
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 0, 5, 0, 0, 1)}), 0);
  EXPECT_EQ(Kinds(s), std::vector<std::string>{"unordered"});
  EXPECT_EQ(s.error_list[0].box, 1);
}

TEST(ScorePallet, ForeignPackagesCountAsBoxesAndErrors) {
  const Instance in = MakePallet({}, {{10, 10, 5}});
  const PalletScore s = ScorePackList(in, Bin({At(in, 0, 0, 0, 0, 0)}), 0, 2);
  EXPECT_EQ(s.boxes, 3);
  EXPECT_EQ(Kinds(s), (std::vector<std::string>{"unordered", "unordered"}));
  EXPECT_EQ(s.error_list[0].box, -1);
  EXPECT_DOUBLE_EQ(s.right_stuff, 1.0 / 3);
  EXPECT_DOUBLE_EQ(s.volume_density, 1);  // outside the geometry
}

TEST(ScorePallet, WeightLimitIsOneErrorPerPallet) {
  const Instance in = MakePallet({.max_weight = 1.5}, {{5, 5, 2}});
  const PalletScore s = ScorePallet(
      in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 0, 5, 0, 0, 1), At(in, 0, 0, 5, 0, 2)}), 0);
  EXPECT_EQ(Kinds(s), std::vector<std::string>{"weight"});
}

TEST(ScorePallet, HeightLimitIsOneErrorPerPallet) {
  const Instance in = MakePallet({.size = {10, 10, 5}}, {{10, 10, 3}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0), At(in, 0, 0, 0, 3, 1)}), 0);
  EXPECT_EQ(Kinds(s), std::vector<std::string>{"height"});
  EXPECT_DOUBLE_EQ(s.height, 6);
}

TEST(ScorePallet, MissingBoxesDivideRightStuff) {
  const Instance in = MakePallet({}, {{10, 10, 5}});
  const PalletScore s = ScorePallet(in, Bin({At(in, 0, 0, 0, 0, 0)}), 3);
  EXPECT_EQ(s.missing, 3);
  EXPECT_DOUBLE_EQ(s.right_stuff, 0.25);
  EXPECT_NEAR(s.score, 25 * (5 + 1.0 / 3) / 6, 1e-9);
}

TEST(ScorePallet, WeightsSelectTerms) {
  const Instance in = MakePallet({}, {{10, 10, 4}, {5, 5, 4}});
  const PackedBin bin = Bin({At(in, 0, 0, 0, 0, 0), At(in, 1, 0, 0, 4, 1)});
  ScoreConfig only_density;
  only_density.w_overhang = only_density.w_overlap_fraction = only_density.w_connections_below =
      only_density.w_cog_height = only_density.w_cog_offset = 0;
  EXPECT_DOUBLE_EQ(ScorePallet(in, bin, 0, only_density).score, 62.5);
  ScoreConfig no_right_stuff = only_density;
  no_right_stuff.w_right_stuff = 0;
  EXPECT_DOUBLE_EQ(ScorePallet(in, bin, 1, no_right_stuff).score, 62.5);  // missing ignored
  EXPECT_DOUBLE_EQ(ScorePallet(in, bin, 1, only_density).score, 62.5 * 2 / 3);
}

TEST(ScorePallet, EmptyPalletScoresZero) {
  const Instance in = MakePallet({}, {{10, 10, 5}});
  const PalletScore s = ScorePallet(in, Bin({}), 2);
  EXPECT_EQ(s.boxes, 0);
  EXPECT_DOUBLE_EQ(s.score, 0);
  EXPECT_DOUBLE_EQ(s.right_stuff, 0);
}

}  // namespace
}  // namespace jp
