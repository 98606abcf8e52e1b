#include "service/render/plan_scene.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace jp::render {
namespace {

nlohmann::json Plan() {
  return nlohmann::json::parse(R"({
    "order_id": "PO-9", "units": "mm",
    "bins": [
      {"index": 0, "size": [1200, 800, 1000], "placements": [
        {"sku": "A", "unit": 0, "position": [0, 0, 0], "size": [400, 300, 200], "sequence": 0},
        {"sku": "B", "unit": 1, "position": [400, 0, 0], "size": [400, 300, 200.5], "sequence": 1}
      ]},
      {"index": 1, "size": [1200, 800, 1000], "placements": []}
    ]})");
}

TEST(ReadPlanScene, ReadsTheBinAsked) {
  PlanScene s = ReadPlanScene(Plan(), 0);
  ASSERT_TRUE(s.scene) << s.errors.Summary();
  EXPECT_EQ(s.bins, 2u);
  EXPECT_EQ(s.scene->bin_size, (std::array<double, 3>{1200, 800, 1000}));
  ASSERT_EQ(s.scene->boxes.size(), 2u);
  EXPECT_EQ(s.scene->boxes[1].sku, "B");
  EXPECT_EQ(s.scene->boxes[1].unit, 1);
  EXPECT_EQ(s.scene->boxes[1].position[0], 400);
  EXPECT_EQ(s.scene->boxes[1].size[2], 200.5);
  EXPECT_EQ(s.scene->boxes[1].sequence, 1);
  EXPECT_EQ(s.scene->title, "PO-9, bin 0 (2 bins)");
  PlanScene empty = ReadPlanScene(Plan(), 1);
  ASSERT_TRUE(empty.scene);
  EXPECT_TRUE(empty.scene->boxes.empty());
}

TEST(ReadPlanScene, NoSuchBin) {
  for (std::int64_t k : {-1, 2, 1000}) {
    PlanScene s = ReadPlanScene(Plan(), k);
    EXPECT_TRUE(s.no_such_bin) << k;
    EXPECT_FALSE(s.scene);
    EXPECT_TRUE(s.errors.errors.empty());
    EXPECT_EQ(s.bins, 2u);
  }
}

TEST(ReadPlanScene, NamesEveryBadFieldByPointer) {
  nlohmann::json plan = Plan();
  plan["bins"][0]["placements"][0]["size"][1] = 0;
  plan["bins"][0]["placements"][1].erase("sku");
  plan["bins"][0]["placements"][1]["position"] = "here";
  PlanScene s = ReadPlanScene(plan, 0);
  EXPECT_FALSE(s.scene);
  EXPECT_FALSE(s.no_such_bin);
  const std::string summary = s.errors.Summary();
  EXPECT_NE(summary.find("/bins/0/placements/0/size/1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("/bins/0/placements/1/sku"), std::string::npos) << summary;
  EXPECT_NE(summary.find("/bins/0/placements/1/position"), std::string::npos) << summary;
}

TEST(ReadPlanScene, NotAPlan) {
  EXPECT_NE(ReadPlanScene(nlohmann::json::array(), 0).errors.Summary().find("object"),
            std::string::npos);
  EXPECT_NE(ReadPlanScene(nlohmann::json::object(), 0).errors.Summary().find("/bins"),
            std::string::npos);
  EXPECT_NE(ReadPlanScene(nlohmann::json{{"bins", 3}}, 0).errors.Summary().find("array"),
            std::string::npos);
}

}  // namespace
}  // namespace jp::render
