// InstanceBuilder names the field it rejects as data (InstanceField), not as a JSON pointer.
#include "core/model/instance.h"

#include <gtest/gtest.h>

#include <cmath>

namespace jp {
namespace {

using Part = InstanceField::Part;

InstanceBuilder Valid() {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"a", {1, 2, 3}, 2, 1.0, Rotation::kAny});
  b.AddItem({"b", {1, 2, 3}, 2, 1.0, Rotation::kAny});
  return b;
}

InstanceField Rejected(InstanceBuilder b, std::string* message = nullptr) {
  InstanceField field;
  Result<Instance> in = std::move(b).Build(&field);
  EXPECT_FALSE(in.ok());
  if (message) *message = in.status().message();
  EXPECT_EQ(in.status().message().find('/'), std::string::npos) << in.status().message();
  return field;
}

TEST(InstanceBuilder, ValidInstanceLeavesTheFieldEmpty) {
  InstanceField field;
  Result<Instance> in = Valid().Build(&field);
  ASSERT_TRUE(in.ok()) << in.status().ToString();
  EXPECT_EQ(field.part, Part::kNone);
  EXPECT_EQ(in->total_units(), 4);
}

TEST(InstanceBuilder, ReportsWhichFieldItRejects) {
  InstanceBuilder b = Valid();
  b.SetBin({{10, 0, 10}});
  std::string message;
  InstanceField f = Rejected(std::move(b), &message);
  EXPECT_EQ(f.part, Part::kBinSize);
  EXPECT_EQ(f.axis, 1);
  EXPECT_EQ(message, "bin size axis 1: " + f.problem);

  b = Valid();
  b.SetBin({{10, 10, 10}, -1.0});
  EXPECT_EQ(Rejected(std::move(b)).part, Part::kBinMaxWeight);

  EXPECT_EQ(Rejected(InstanceBuilder().SetBin({{10, 10, 10}})).part, Part::kItems);

  b = Valid();
  b.AddItem({"c", {1, 2, kMaxTicks + 1}, 1, 0, Rotation::kAny});
  f = Rejected(std::move(b), &message);
  EXPECT_EQ(f.part, Part::kItemSize);
  EXPECT_EQ(f.item, 2);
  EXPECT_EQ(f.axis, 2);
  EXPECT_EQ(message, "item 2 size axis 2: must be in (0, " + std::to_string(kMaxTicks) + "] ticks");

  b = Valid();
  b.AddItem({"c", {1, 2, 3}, 0, 0, Rotation::kAny});
  f = Rejected(std::move(b));
  EXPECT_EQ(f.part, Part::kItemQuantity);
  EXPECT_EQ(f.item, 2);

  b = Valid();
  b.AddItem({"c", {1, 2, 3}, 1, -2, Rotation::kAny});
  EXPECT_EQ(Rejected(std::move(b)).part, Part::kItemWeight);

  b = Valid();
  b.SetOptions({.min_support = 1.5});
  EXPECT_EQ(Rejected(std::move(b)).part, Part::kOptionMinSupport);

  for (double margin : {-0.01, 1.01, std::nan("")}) {
    b = Valid();
    b.SetOptions({.stability = {.lateral_g = 0.2, .lateral_margin = margin}});
    f = Rejected(std::move(b), &message);
    EXPECT_EQ(f.part, Part::kOptionLateralMargin);
    EXPECT_EQ(message, "option lateral_margin: must be in [0, 1]");
  }
  b = Valid();
  b.SetOptions({.stability = {.lateral_g = 0.2, .lateral_margin = 1}});
  EXPECT_TRUE(std::move(b).Build().ok());

  b = Valid();
  b.AddItem({"c", {1, 2, 3}, kMaxUnits, 0, Rotation::kAny});
  f = Rejected(std::move(b));
  EXPECT_EQ(f.part, Part::kItems);
  EXPECT_EQ(f.problem, "at most " + std::to_string(kMaxUnits) + " units in all");
}

TEST(Orientations, CountsPerRotationRule) {
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kAny, kAnyAxisVertical).size(), 6u);
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kUpright, kAnyAxisVertical).size(), 2u);
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kNone, kAnyAxisVertical).size(), 1u);
  EXPECT_EQ(AllowedOrientations({2, 2, 3}, Rotation::kAny, kAnyAxisVertical).size(), 3u);
  EXPECT_EQ(AllowedOrientations({2, 2, 2}, Rotation::kAny, kAnyAxisVertical).size(), 1u);
  EXPECT_EQ(AllowedOrientations({2, 2, 3}, Rotation::kUpright, kAnyAxisVertical).size(), 1u);
  for (const Dims& d : AllowedOrientations({1, 2, 3}, Rotation::kUpright, kAnyAxisVertical))
    EXPECT_EQ(d[2], 3);
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kAny, kAnyAxisVertical)[0],
            (Dims{1, 2, 3}));  // given first
}

// allowed_vertical narrows the rotation rule to the listed vertical axes, either yaw each.
TEST(Orientations, AllowedVerticalNarrowsTheRotationRule) {
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kAny, 0b111).size(), 6u);
  const std::vector<Dims> no_x = AllowedOrientations({1, 2, 3}, Rotation::kAny, 0b110);
  EXPECT_EQ(no_x.size(), 4u);
  for (const Dims& d : no_x) EXPECT_NE(d[2], 1) << "x stands vertical";
  EXPECT_EQ(no_x[0], (Dims{1, 2, 3}));  // the given one first when it is allowed
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kAny, 0b001),
            (std::vector<Dims>{{2, 3, 1}, {3, 2, 1}}));
  EXPECT_EQ(AllowedOrientations({1, 2, 3}, Rotation::kUpright, 0b100).size(), 2u);
  EXPECT_TRUE(AllowedOrientations({1, 2, 3}, Rotation::kUpright, 0b011).empty());
  EXPECT_EQ(AllowedOrientations({2, 2, 3}, Rotation::kAny, 0b011).size(), 2u);  // 2 up, turned
  ItemType item{"a", {1, 2, 3}, 1, 0, Rotation::kAny};
  item.allowed_vertical = 0b010;
  EXPECT_EQ(AllowedOrientations(item), AllowedOrientations({1, 2, 3}, Rotation::kAny, 0b010));
}

TEST(Orientations, BuildRejectsAnEmptyOrConflictingAllowedVertical) {
  for (auto [rotation, vertical] :
       {std::pair{Rotation::kAny, VerticalAxes{0}}, std::pair{Rotation::kAny, VerticalAxes{0b1000}},
        std::pair{Rotation::kUpright, VerticalAxes{0b011}},
        std::pair{Rotation::kNone, VerticalAxes{0b001}}}) {
    InstanceBuilder b;
    b.SetBin({{10, 10, 10}});
    ItemType item{"a", {1, 2, 3}, 1, 0, rotation};
    item.allowed_vertical = vertical;
    b.AddItem(item);
    InstanceField f;
    Result<Instance> in = std::move(b).Build(&f);
    ASSERT_FALSE(in.ok());
    EXPECT_EQ(f.part, InstanceField::Part::kItemAllowedVertical);
    EXPECT_EQ(f.item, 0);
    EXPECT_NE(in.status().message().find("allowed_vertical"), std::string::npos);
  }
}

// options.buffer: margin ceil(b x d), the box at offset floor(margin / 2), z untouched.
TEST(InstanceBuffer, MarginsReservationsAndBounds) {
  EXPECT_EQ(BufferMargin(0, 20), 0);
  EXPECT_EQ(BufferMargin(0.1, 20), 2);
  EXPECT_EQ(BufferMargin(0.1, 30), 3);  // 0.1 x 30 is 3.0000000000000004 in doubles
  EXPECT_EQ(BufferMargin(0.1, 31), 4);
  EXPECT_EQ(BufferMargin(0.05, 10), 1);
  EXPECT_EQ(ReservedSize({20, 31, 7}, 0.1), (Dims{22, 35, 7}));
  EXPECT_EQ(ReservationOffset({20, 31, 7}, 0.1), (Point{1, 2, 0}));
  const Box r = ReservationOf(BoxAt({5, 5, 3}, {20, 31, 7}), 0.1);
  EXPECT_EQ(r.lo, (Point{4, 3, 3}));
  EXPECT_EQ(r.hi, (Point{26, 38, 10}));

  for (double buffer : {-0.01, 0.51, std::nan("")}) {
    InstanceBuilder b;
    b.SetBin({{10, 10, 10}});
    b.AddItem({"a", {1, 1, 1}});
    b.SetOptions({.buffer = buffer});
    InstanceField field;
    Result<Instance> in = std::move(b).Build(&field);
    ASSERT_FALSE(in.ok());
    EXPECT_EQ(field.part, Part::kOptionBuffer);
  }
}

}  // namespace
}  // namespace jp
