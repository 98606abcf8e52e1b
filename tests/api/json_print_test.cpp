#include "api/json_print.h"

#include <gtest/gtest.h>

namespace jp::api {
namespace {

using nlohmann::ordered_json;

TEST(PrettyJson, KeepsScalarContainersOnOneLine) {
  ordered_json doc = ordered_json::parse(R"({"planner": "jampack", "bins": [{"index": 0,
      "size": [10, 10, 5.5], "placements": [{"sku": "A\"", "position": [0, 0, 0], "support": 1.0},
      {"sku": "B", "position": [4, 0, 0], "support": 0.5}], "empty": [], "none": {}}],
      "stats": {"bins": 1, "top_down_buildable": true, "x": null}})");
  EXPECT_EQ(PrettyJson(doc),
            "{\n"
            "  \"planner\": \"jampack\",\n"
            "  \"bins\": [\n"
            "    {\n"
            "      \"index\": 0,\n"
            "      \"size\": [10, 10, 5.5],\n"
            "      \"placements\": [\n"
            "        {\"sku\": \"A\\\"\", \"position\": [0, 0, 0], \"support\": 1.0},\n"
            "        {\"sku\": \"B\", \"position\": [4, 0, 0], \"support\": 0.5}\n"
            "      ],\n"
            "      \"empty\": [],\n"
            "      \"none\": {}\n"
            "    }\n"
            "  ],\n"
            "  \"stats\": {\"bins\": 1, \"top_down_buildable\": true, \"x\": null}\n"
            "}");
  EXPECT_EQ(ordered_json::parse(PrettyJson(doc)), doc);
}

TEST(PrettyJson, Scalars) {
  EXPECT_EQ(PrettyJson(ordered_json(3)), "3");
  EXPECT_EQ(PrettyJson(ordered_json("x")), "\"x\"");
  EXPECT_EQ(PrettyJson(ordered_json::array()), "[]");
  EXPECT_EQ(PrettyJson(ordered_json::parse("[[1], [2, [3]]]")),
            "[\n  [1],\n  [\n    2,\n    [3]\n  ]\n]");
}

}  // namespace
}  // namespace jp::api
