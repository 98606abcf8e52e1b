// SceneOf: a plan's bin as a scene in metres and kg, bodies in sequence order.
#include <utility>

#include <gtest/gtest.h>

#include "sim/simulate.h"

namespace jp::sim {
namespace {

TEST(SceneOfTest, MetresMassesFrictionAndSequenceOrder) {
  BinType bin;
  bin.size = {1200, 800, 1000};
  bin.walls = true;
  PackingOptions options;
  options.stability.friction = 0.7;
  InstanceBuilder builder;
  builder.SetBin(bin).AddItem(ItemType{"A", {400, 300, 200}, 2, 12.5}).SetOptions(options);
  Result<Instance> instance = std::move(builder).Build();
  ASSERT_TRUE(instance.ok()) << instance.status().ToString();
  PackedBin packed;
  // Listed out of sequence: the scene follows `sequence`.
  packed.placements.push_back(Placement{0, 1, {0, 0, 200}, {300, 400, 200}, 1});
  packed.placements.push_back(Placement{0, 0, {0, 0, 0}, {400, 300, 200}, 0});
  const Scene scene = SceneOf(*instance, packed, 0.001);
  EXPECT_DOUBLE_EQ(scene.container[0], 1.2);
  EXPECT_DOUBLE_EQ(scene.container[2], 1.0);
  EXPECT_TRUE(scene.walls);
  EXPECT_DOUBLE_EQ(scene.friction, 0.7);
  ASSERT_EQ(scene.bodies.size(), 2u);
  EXPECT_DOUBLE_EQ(scene.bodies[0].lo[2], 0);
  EXPECT_DOUBLE_EQ(scene.bodies[0].size[0], 0.4);
  EXPECT_DOUBLE_EQ(scene.bodies[1].lo[2], 0.2);
  EXPECT_DOUBLE_EQ(scene.bodies[1].size[0], 0.3);
  EXPECT_DOUBLE_EQ(scene.bodies[1].mass, 12.5);
  EXPECT_FALSE(scene.deck);
}

TEST(SceneOfTest, APalletStandsOnItsDeck) {
  BinType bin;
  bin.size = {1200, 800, 1000};
  bin.overhang = {50, 0};
  InstanceBuilder builder;
  builder.SetBin(bin).AddItem(ItemType{"A", {400, 300, 200}, 1, 12.5});
  Result<Instance> instance = std::move(builder).Build();
  ASSERT_TRUE(instance.ok()) << instance.status().ToString();
  PackedBin packed;
  packed.placements.push_back(Placement{0, 0, {-50, 0, 0}, {400, 300, 200}, 0});
  const Scene scene = SceneOf(*instance, packed, 0.001);
  EXPECT_TRUE(scene.deck);
  EXPECT_DOUBLE_EQ(scene.bodies[0].lo[0], -0.05);
}

}  // namespace
}  // namespace jp::sim
