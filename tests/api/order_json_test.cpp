#include "api/order_json.h"
#include "core/planners/registry.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace jp::api {
namespace {

using nlohmann::json;

json MinimalOrder() {
  return json::parse(R"({"bin": {"size": [10, 10, 10]},
                         "items": [{"sku": "A", "size": [4, 4, 8]}]})");
}

// The errors of an order that must be rejected, as "pointer: message" lines.
std::vector<std::string> ErrorsOf(const json& doc) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(doc, &errors).has_value()) << doc.dump();
  EXPECT_FALSE(errors.syntax);
  std::vector<std::string> out;
  for (const FieldError& e : errors.errors) out.push_back(e.pointer + ": " + e.message);
  return out;
}

// One error expected: its "pointer: message".
std::string OnlyError(const json& doc) {
  std::vector<std::string> errors = ErrorsOf(doc);
  EXPECT_EQ(errors.size(), 1u) << testing::PrintToString(errors);
  return errors.empty() ? "" : errors.front();
}

TEST(ParseOrder, AppliesDefaults) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(MinimalOrder(), &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->order_id, "");
  EXPECT_EQ(order->units, "mm");
  EXPECT_EQ(order->planner, Planner::kJampack);
  EXPECT_EQ(order->ticks_per_unit, 1);
  const Instance& in = order->instance;
  EXPECT_EQ(in.bin().size, (Dims{10, 10, 10}));
  EXPECT_TRUE(std::isinf(in.bin().max_weight));
  ASSERT_EQ(in.items().size(), 1u);
  EXPECT_EQ(in.items()[0].sku, "A");
  EXPECT_EQ(in.items()[0].size, (Dims{4, 4, 8}));
  EXPECT_EQ(in.items()[0].quantity, 1);
  EXPECT_EQ(in.items()[0].weight, 0);
  EXPECT_EQ(in.items()[0].rotation, Rotation::kAny);
  EXPECT_EQ(in.options().min_support, 0.75);
  EXPECT_TRUE(in.options().sort_items);
  EXPECT_EQ(in.total_units(), 1);
}

TEST(ParseOrder, ReadsEveryField) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(R"({
      "order_id": "PO-1", "units": "cm", "planner": "ep-ffd",
      "bin": {"size": [120, 80, 100], "max_weight": 500},
      "items": [{"sku": "A", "size": [40, 30, 20], "quantity": 3, "weight": 4.5, "rotation": "upright"},
                {"sku": "B", "size": [10, 10, 10], "rotation": "none"}],
      "options": {"min_support": 0.5, "keep_order": true}, "future_field": {"x": 1}})",
                                          &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->order_id, "PO-1");
  EXPECT_EQ(order->units, "cm");
  EXPECT_EQ(order->planner, Planner::kEpFfd);
  EXPECT_EQ(order->instance.bin().max_weight, 500);
  EXPECT_EQ(order->instance.items()[0].quantity, 3);
  EXPECT_EQ(order->instance.items()[0].weight, 4.5);
  EXPECT_EQ(order->instance.items()[0].rotation, Rotation::kUpright);
  EXPECT_EQ(order->instance.items()[1].rotation, Rotation::kNone);
  EXPECT_EQ(order->instance.options().min_support, 0.5);
  EXPECT_FALSE(order->instance.options().sort_items);
  EXPECT_EQ(order->instance.total_units(), 4);
  EXPECT_EQ(order->bin_size, (std::array<double, 3>{120, 80, 100}));
  EXPECT_EQ(order->item_sizes[1], (std::array<double, 3>{10, 10, 10}));
}

// callback_url is read with the order's other header fields; its syntax is callback_url.h's.
TEST(ParseOrder, ReadsAndChecksTheCallbackUrl) {
  json doc = MinimalOrder();
  ValidationErrors errors;
  std::optional<Order> plain = ParseOrder(doc, &errors);
  ASSERT_TRUE(plain) << errors.Summary();
  EXPECT_EQ(plain->callback_url, "");
  doc["callback_url"] = "https://wms.example.com/hook";
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->callback_url, "https://wms.example.com/hook");
  doc["callback_url"] = "gopher://wms.example.com/";
  EXPECT_EQ(OnlyError(doc), "/callback_url: must be an absolute http:// or https:// URL");
  doc["callback_url"] = 7;
  EXPECT_EQ(OnlyError(doc).rfind("/callback_url: ", 0), 0u);
  doc["callback_url"] = "";
  EXPECT_EQ(OnlyError(doc).rfind("/callback_url: ", 0), 0u);
}

TEST(ParseOrder, AcceptsEveryUnit) {
  for (const char* units : {"mm", "cm", "m", "in"}) {
    json doc = MinimalOrder();
    doc["units"] = units;
    ValidationErrors errors;
    ASSERT_TRUE(ParseOrder(doc, &errors)) << units << ": " << errors.Summary();
  }
}

TEST(ParseOrder, WholeFloatQuantityIsAnInteger) {
  json doc = MinimalOrder();
  doc["items"][0]["quantity"] = 3.0;
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->instance.items()[0].quantity, 3);
}

TEST(ParseOrder, IgnoresUnknownItemFields) {
  json doc = MinimalOrder();
  doc["items"][0]["colour"] = "red";
  doc["bin"]["label"] = 7;
  ValidationErrors errors;
  EXPECT_TRUE(ParseOrder(doc, &errors)) << errors.Summary();
}

TEST(ParseOrder, RejectsDocumentsThatAreNotObjects) {
  EXPECT_EQ(OnlyError(json::array()), ": must be a JSON object");
  EXPECT_EQ(OnlyError(json(3)), ": must be a JSON object");
}

TEST(ParseOrder, HeaderFields) {
  json doc = MinimalOrder();
  doc["order_id"] = 17;
  EXPECT_EQ(OnlyError(doc), "/order_id: must be a string of at most 256 bytes");
  doc = MinimalOrder();
  doc["units"] = "parsec";
  EXPECT_EQ(OnlyError(doc), "/units: must be one of mm, cm, m, in");
  doc = MinimalOrder();
  doc["planner"] = "greedy";
  EXPECT_EQ(OnlyError(doc),
            "/planner: must be one of jampack, ep-ffd, layered, heightmap, quasi-online, auto");
  doc["planner"] = 1;
  EXPECT_EQ(OnlyError(doc),
            "/planner: must be one of jampack, ep-ffd, layered, heightmap, quasi-online, auto");
}

TEST(ParseOrder, BinFields) {
  json doc = MinimalOrder();
  doc.erase("bin");
  EXPECT_EQ(OnlyError(doc), "/bin: is required");
  doc["bin"] = "big";
  EXPECT_EQ(OnlyError(doc), "/bin: must be an object");
  doc["bin"] = json::object();
  EXPECT_EQ(OnlyError(doc), "/bin/size: is required");
  doc["bin"] = {{"size", {10, 10}}};
  EXPECT_EQ(OnlyError(doc), "/bin/size: must be an array of 3 numbers");
  doc["bin"] = {{"size", {10, 10, 10, 10}}};
  EXPECT_EQ(OnlyError(doc), "/bin/size: must be an array of 3 numbers");
  doc["bin"] = {{"size", {10, "10", 10}}};
  EXPECT_EQ(OnlyError(doc), "/bin/size/1: must be a number");
  doc["bin"] = {{"size", {10, 10, 0}}};
  EXPECT_EQ(OnlyError(doc), "/bin/size/2: must be > 0");
  doc["bin"] = {{"size", {1e308, 10, 10}}};
  EXPECT_EQ(OnlyError(doc), "/bin/size/0: must be <= 1000000");
  doc["bin"] = {{"size", {10, 10, 10}}, {"max_weight", -1}};
  EXPECT_EQ(OnlyError(doc), "/bin/max_weight: must be a number >= 0");
  doc["bin"] = {{"size", {10, 10, 10}}, {"max_weight", "500"}};
  EXPECT_EQ(OnlyError(doc), "/bin/max_weight: must be a number >= 0");
}

TEST(ParseOrder, PalletKindAndOverhang) {
  json doc = MinimalOrder();
  std::optional<Order> plain = ParseOrder(doc, nullptr);
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->instance.bin().kind, BinKind::kBin);
  EXPECT_FALSE(plain->instance.bin().is_pallet());
  EXPECT_EQ(plain->instance.bin().overhang, (std::array<Length, 2>{0, 0}));

  doc["bin"]["kind"] = "pallet";
  std::optional<Order> pallet = ParseOrder(doc, nullptr);
  ASSERT_TRUE(pallet);
  EXPECT_EQ(pallet->instance.bin().kind, BinKind::kPallet);
  EXPECT_EQ(pallet->instance.bin().overhang, (std::array<Length, 2>{0, 0}));

  doc = MinimalOrder();  // overhang alone implies a pallet
  doc["bin"]["overhang"] = {2, 10};
  ValidationErrors errors;
  std::optional<Order> over = ParseOrder(doc, &errors);
  ASSERT_TRUE(over) << errors.Summary();
  EXPECT_TRUE(over->instance.bin().is_pallet());
  EXPECT_EQ(over->instance.bin().overhang, (std::array<Length, 2>{2, 10}));
  EXPECT_EQ(over->bin_overhang, (std::array<double, 2>{2, 10}));
}

TEST(ParseOrder, OverhangIsOnTheTickGrid) {
  // Integral sizes, a half-unit overhang: the grid is chosen so the overhang is whole too.
  json doc = MinimalOrder();
  doc["bin"]["overhang"] = {0.5, 0};
  std::optional<Order> order = ParseOrder(doc, nullptr);
  ASSERT_TRUE(order);
  EXPECT_EQ(order->ticks_per_unit, 10);
  EXPECT_EQ(order->instance.bin().overhang, (std::array<Length, 2>{5, 0}));
  // Finer than the finest grid it can have, it rounds down: never more than allowed.
  doc["bin"]["overhang"] = {0.00049, 0.0015};
  order = ParseOrder(doc, nullptr);
  ASSERT_TRUE(order);
  EXPECT_EQ(order->ticks_per_unit, 1000);
  EXPECT_EQ(order->instance.bin().overhang, (std::array<Length, 2>{0, 1}));
}

TEST(ParseOrder, PalletFieldErrors) {
  json doc = MinimalOrder();
  doc["bin"]["kind"] = "crate";
  EXPECT_EQ(OnlyError(doc), "/bin/kind: must be one of bin, pallet");
  doc = MinimalOrder();
  doc["bin"]["overhang"] = 5;
  EXPECT_EQ(OnlyError(doc), "/bin/overhang: must be an array [x, y] of 2 numbers (per side)");
  doc["bin"]["overhang"] = {1, 2, 3};
  EXPECT_EQ(OnlyError(doc), "/bin/overhang: must be an array [x, y] of 2 numbers (per side)");
  doc["bin"]["overhang"] = {1, "2"};
  EXPECT_EQ(OnlyError(doc), "/bin/overhang/1: must be a number");
  doc["bin"]["overhang"] = {-1, 0};
  EXPECT_EQ(OnlyError(doc),
            "/bin/overhang/0: must be in [0, 10] (at most the bin's size on that axis)");
  doc["bin"]["overhang"] = {0, 10.5};
  EXPECT_EQ(OnlyError(doc),
            "/bin/overhang/1: must be in [0, 10] (at most the bin's size on that axis)");
  doc["bin"]["overhang"] = {10, 10};  // the bound itself is allowed
  EXPECT_TRUE(ParseOrder(doc, nullptr));
  doc["bin"]["kind"] = "bin";
  EXPECT_EQ(OnlyError(doc),
            "/bin/overhang: must be [0, 0] for kind \"bin\" (overhang is for "
            "pallets)");
  doc["bin"]["overhang"] = {0, 0};
  EXPECT_TRUE(ParseOrder(doc, nullptr));
  doc["bin"]["kind"] = "pallet";
  doc["bin"]["walls"] = true;
  EXPECT_EQ(OnlyError(doc), "/bin/walls: must be false for a pallet (open sides)");
}

TEST(ParseOrder, NonFiniteNumbersBuiltInMemoryAreRejected) {
  json doc = MinimalOrder();
  doc["bin"]["size"][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(OnlyError(doc), "/bin/size/0: must be a finite number");
  doc = MinimalOrder();
  doc["items"][0]["weight"] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(OnlyError(doc), "/items/0/weight: must be a number >= 0");
}

TEST(ParseOrder, ItemsList) {
  json doc = MinimalOrder();
  doc.erase("items");
  EXPECT_EQ(OnlyError(doc), "/items: is required");
  doc["items"] = json::array();
  EXPECT_EQ(OnlyError(doc), "/items: must not be empty");
  doc["items"] = json::object();
  EXPECT_EQ(OnlyError(doc), "/items: must be an array");
  doc["items"] = {5};
  EXPECT_EQ(OnlyError(doc), "/items/0: must be an object");
}

TEST(ParseOrder, ItemFields) {
  auto with = [](const char* key, json value) {
    json doc = MinimalOrder();
    doc["items"][0][key] = std::move(value);
    return doc;
  };
  const std::string sku = "/items/0/sku: must be a non-empty string of at most 128 bytes";
  EXPECT_EQ(OnlyError(with("sku", "")), sku);
  EXPECT_EQ(OnlyError(with("sku", 12)), sku);
  EXPECT_EQ(OnlyError(with("size", {1, 2})), "/items/0/size: must be an array of 3 numbers");
  EXPECT_EQ(OnlyError(with("size", {1, -2, 3})), "/items/0/size/1: must be > 0");
  EXPECT_EQ(OnlyError(with("size", {1, 2, "NaN"})), "/items/0/size/2: must be a number");
  const std::string quantity = "/items/0/quantity: must be an integer in [1, 200000]";
  EXPECT_EQ(OnlyError(with("quantity", 0)), quantity);
  EXPECT_EQ(OnlyError(with("quantity", -3)), quantity);
  EXPECT_EQ(OnlyError(with("quantity", 1e9)), quantity);
  EXPECT_EQ(OnlyError(with("quantity", 2.5)), quantity);
  EXPECT_EQ(OnlyError(with("quantity", "3")), quantity);
  EXPECT_EQ(OnlyError(with("quantity", 18446744073709551615u)), quantity);
  EXPECT_EQ(OnlyError(with("weight", -0.5)), "/items/0/weight: must be a number >= 0");
  EXPECT_EQ(OnlyError(with("rotation", "sideways")),
            "/items/0/rotation: must be one of any, upright, none");
  json doc = MinimalOrder();
  doc["items"][0].erase("sku");
  EXPECT_EQ(OnlyError(doc), "/items/0/sku: is required");
  doc = MinimalOrder();
  doc["items"][0].erase("size");
  EXPECT_EQ(OnlyError(doc), "/items/0/size: is required");
}

// items[].article and items[].barcodes: the VMAC fields a pack list repeats (api/vmac_xml.h).
TEST(ParseOrder, ArticleAndBarcodes) {
  json doc = MinimalOrder();
  doc["items"][0]["quantity"] = 2;
  doc["items"][0]["article"] = {{"id", "83774"}, {"description", "12OZ CN"}, {"family", "2"}};
  doc["items"][0]["barcodes"] = {"0001", "0002"};
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  ASSERT_TRUE(order->item_articles[0]);
  EXPECT_EQ(order->item_articles[0]->id, "83774");
  EXPECT_EQ(order->item_articles[0]->description, "12OZ CN");
  EXPECT_EQ(order->item_articles[0]->type, "");
  EXPECT_EQ(order->item_articles[0]->family, "2");
  EXPECT_EQ(order->item_barcodes[0], (std::vector<std::string>{"0001", "0002"}));

  // Absent: no article, no barcodes.
  order = ParseOrder(MinimalOrder(), &errors);
  ASSERT_TRUE(order);
  EXPECT_FALSE(order->item_articles[0]);
  EXPECT_TRUE(order->item_barcodes[0].empty());

  json bad = doc;
  bad["items"][0]["barcodes"] = {"0001"};
  EXPECT_EQ(OnlyError(bad),
            "/items/0/barcodes: must hold as many barcodes as the line's quantity (2), not 1");
  bad = doc;
  bad["items"][0]["barcodes"] = {"0001", ""};
  EXPECT_EQ(OnlyError(bad), "/items/0/barcodes/1: must be a non-empty string of at most 128 bytes");
  bad = doc;
  bad["items"][0]["barcodes"] = "0001";
  EXPECT_EQ(OnlyError(bad), "/items/0/barcodes: must be an array of strings");
  bad = doc;
  bad["items"][0]["article"].erase("id");
  EXPECT_EQ(OnlyError(bad), "/items/0/article/id: is required");
  bad = doc;
  bad["items"][0]["article"]["description"] = std::string(257, 'd');
  EXPECT_EQ(
      OnlyError(bad),
      "/items/0/article/description: must be a string of at most 256 bytes (this one has 257)");
  bad = doc;
  bad["items"][0]["article"] = "83774";
  EXPECT_EQ(OnlyError(bad), "/items/0/article: must be an object");
}

TEST(ParseOrder, Options) {
  json doc = MinimalOrder();
  doc["options"] = 1;
  EXPECT_EQ(OnlyError(doc), "/options: must be an object");
  doc["options"] = {{"min_support", 1.5}};
  EXPECT_EQ(OnlyError(doc), "/options/min_support: must be a number in [0, 1]");
  doc["options"] = {{"min_support", -0.1}};
  EXPECT_EQ(OnlyError(doc), "/options/min_support: must be a number in [0, 1]");
  doc["options"] = {{"keep_order", "yes"}};
  EXPECT_EQ(OnlyError(doc), "/options/keep_order: must be true or false");
}

TEST(ParseOrder, StringsAreLimited) {
  json doc = MinimalOrder();
  doc["order_id"] = std::string(256, 'o');
  doc["items"][0]["sku"] = std::string(128, 's');
  ValidationErrors errors;
  EXPECT_TRUE(ParseOrder(doc, &errors)) << errors.Summary();  // exactly at the limits

  doc["order_id"] = std::string(257, 'o');
  doc["items"][0]["sku"] = std::string(100 * 1024, 's');
  EXPECT_EQ(ErrorsOf(doc),
            (std::vector<std::string>{
                "/order_id: must be a string of at most 256 bytes (this one has 257)",
                "/items/0/sku: must be a non-empty string of at most 128 bytes "
                "(this one has 102400)"}));
  // Bytes, not characters: 43 three-byte characters are 129 bytes.
  doc = MinimalOrder();
  std::string wide;
  for (int i = 0; i < 43; ++i) wide += "\xe2\x82\xac";  // U+20AC
  doc["items"][0]["sku"] = wide;
  EXPECT_EQ(OnlyError(doc),
            "/items/0/sku: must be a non-empty string of at most 128 bytes "
            "(this one has 129)");
  doc["items"][0]["sku"] = wide.substr(3);
  EXPECT_TRUE(ParseOrder(doc, &errors)) << errors.Summary();
}

TEST(ParseOrder, StringsMustNotContainControlCharacters) {
  json doc = MinimalOrder();
  doc["items"][0]["sku"] = "A\nB";
  EXPECT_EQ(OnlyError(doc), "/items/0/sku: must not contain control characters");
  doc = MinimalOrder();
  doc["order_id"] = std::string("PO\0", 3);
  EXPECT_EQ(OnlyError(doc), "/order_id: must not contain control characters");
  doc["order_id"] = "PO\x7f";
  EXPECT_EQ(OnlyError(doc), "/order_id: must not contain control characters");
}

TEST(ParseOrder, OversizedEnumTextIsRejectedWithoutEchoingIt) {
  const std::string huge(1 << 20, 'x');
  json doc = MinimalOrder();
  doc["units"] = huge;
  doc["planner"] = huge;
  doc["items"][0]["rotation"] = huge;
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(doc, &errors));
  EXPECT_EQ(errors.Summary(),
            "/units: must be one of mm, cm, m, in; "
            "/planner: must be one of jampack, ep-ffd, layered, heightmap, quasi-online, auto; "
            "/items/0/rotation: must be one of any, upright, none");
}

TEST(ParseOrder, SumOfQuantitiesIsLimited) {
  json doc = MinimalOrder();
  doc["items"][0]["quantity"] = 150000;
  doc["items"].push_back({{"sku", "B"}, {"size", {1, 1, 1}}, {"quantity", 60000}});
  EXPECT_EQ(OnlyError(doc),
            "/items: must have at most 200000 units in all (this order has 210000)");
}

TEST(ParseOrder, NumberOfItemLinesIsLimited) {
  json doc = MinimalOrder();
  doc["items"].push_back({{"sku", "B"}, {"size", {1, 1, 1}}});
  OrderLimits limits;
  limits.max_item_types = 1;
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(doc, &errors, limits));
  EXPECT_EQ(errors.Summary(), "/items: must have at most 1 entries");
}

TEST(ParseOrder, RepeatedSkuNeedsADifferentSize) {
  json doc = MinimalOrder();
  doc["items"].push_back({{"sku", "A"}, {"size", {1, 2, 3}}});
  ValidationErrors errors;
  EXPECT_TRUE(ParseOrder(doc, &errors)) << errors.Summary();
  doc["items"].push_back({{"sku", "A"}, {"size", {8, 4, 4}}, {"rotation", "none"}});
  EXPECT_EQ(OnlyError(doc),
            "/items/2: has the same sku and size as /items/0 (merge the two lines or give them "
            "distinct skus)");
}

TEST(ParseOrder, RepeatedSkuNeedsADifferentSizeOnTheTickGrid) {
  // A plan states sizes on the grid, where these two lines are both 1.001 x 1 x 1.
  json doc = json::parse(R"({"bin": {"size": [10, 10, 10]},
      "items": [{"sku": "A", "size": [1.0004, 1, 1]}, {"sku": "A", "size": [1, 1.0009, 1]}]})");
  EXPECT_EQ(OnlyError(doc),
            "/items/1: has the same sku and size as /items/0 once rounded up to the 0.001 mm grid "
            "(merge the two lines or give them distinct skus)");
  doc["items"][1]["sku"] = "B";
  ValidationErrors errors;
  EXPECT_TRUE(ParseOrder(doc, &errors)) << errors.Summary();
}

TEST(ParseOrder, CollectsEveryError) {
  json doc = json::parse(R"({"planner": "x", "bin": {"size": [0, 1]},
      "items": [{"sku": "A", "size": [1, 1, 1]}, {"sku": "B", "size": [1, 1, -1], "quantity": 0}],
      "options": {"min_support": 2}})");
  EXPECT_EQ(ErrorsOf(doc),
            (std::vector<std::string>{
                "/planner: must be one of jampack, ep-ffd, layered, heightmap, quasi-online, auto",
                "/bin/size: must be an array of 3 numbers", "/items/1/size/2: must be > 0",
                "/items/1/quantity: must be an integer in [1, 200000]",
                "/options/min_support: must be a number in [0, 1]"}));
}

TEST(ParseOrder, CapsTheNumberOfReportedErrors) {
  json doc = MinimalOrder();
  for (int i = 0; i < 10; ++i) doc["items"].push_back({{"sku", "B"}, {"size", {0, 1, 1}}});
  OrderLimits limits;
  limits.max_errors = 3;
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(doc, &errors, limits));
  ASSERT_EQ(errors.errors.size(), 4u);
  EXPECT_EQ(errors.errors.back().message, "7 more errors not shown");
}

TEST(ParseOrder, ReportsInstanceBuilderErrorsWithTheirPointer) {
  // A bin smaller than one tick passes the JSON checks but has zero ticks once rounded down.
  json doc = json::parse(R"({"bin": {"size": [0.0004, 10, 10]},
                              "items": [{"sku": "A", "size": [1, 1, 1]}]})");
  std::string error = OnlyError(doc);
  EXPECT_EQ(error.rfind("/bin/size/0: must be in (0, ", 0), 0u) << error;
}

TEST(Planners, NamesRoundTrip) {
  for (const PlannerEntry& e : PlannerRegistry()) {
    EXPECT_EQ(ParsePlanner(PlannerName(e.planner)), e.planner);
  }
  EXPECT_FALSE(ParsePlanner("JAMPACK"));
}

TEST(Planners, EveryRegisteredPlannerIsReachableFromTheOrder) {
  ASSERT_GE(PlannerRegistry().size(), 3u);
  for (const PlannerEntry& e : PlannerRegistry()) {
    json doc = MinimalOrder();
    doc["planner"] = std::string(e.name);
    ValidationErrors errors;
    std::optional<Order> order = ParseOrder(doc, &errors);
    ASSERT_TRUE(order) << e.name << ": " << errors.Summary();
    EXPECT_EQ(order->planner, e.planner) << e.name;
  }
}

// Issue 8: the stability fields, each with its default, a valid value and every kind of bad one.
TEST(ParseOrder, StabilityDefaults) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(MinimalOrder(), &errors);
  ASSERT_TRUE(order) << errors.Summary();
  const Instance& in = order->instance;
  EXPECT_TRUE(std::isinf(in.items()[0].max_load));
  EXPECT_EQ(in.items()[0].pick_class, 0);
  EXPECT_TRUE(in.items()[0].stackable);
  EXPECT_FALSE(in.bin().walls);
  EXPECT_FALSE(in.bin().cog_window.has_value());
  const StabilityOptions& st = in.options().stability;
  EXPECT_EQ(st.level, StabilityLevel::kSupport);
  EXPECT_EQ(st.com_margin, 5);  // 5 mm at 1 tick per mm
  EXPECT_EQ(st.friction, 0.5);
  EXPECT_EQ(st.lateral_g, 0);
  EXPECT_EQ(st.lateral_margin, 0);
  EXPECT_FALSE(order->simulate);
  EXPECT_EQ(order->shake_g, 0.2);
  EXPECT_FALSE(in.strict_stability());
}

TEST(ParseOrder, ReadsEveryStabilityField) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(R"({
      "bin": {"size": [1200, 800, 1000], "walls": true,
              "cog_window": {"x": [500, 700], "y": [300.5, 499.5], "max_height_fraction": 0.5}},
      "items": [{"sku": "A", "size": [400, 300, 200], "max_load": 12.5, "pick_class": 2,
                 "stackable": false},
                {"sku": "B", "size": [400, 300, 200.5], "pick_class": 5}],
      "options": {"stability": "equilibrium", "com_margin": 2.25, "friction": 0.8,
                  "lateral_g": 0.2, "lateral_margin": 0.05, "simulate": true,
                  "shake_g": 0.3}})",
                                          &errors);
  ASSERT_TRUE(order) << errors.Summary();
  ASSERT_EQ(order->ticks_per_unit, 10);
  const Instance& in = order->instance;
  EXPECT_EQ(in.items()[0].max_load, 12.5);
  EXPECT_EQ(in.items()[0].pick_class, 2);
  EXPECT_FALSE(in.items()[0].stackable);
  EXPECT_EQ(in.items()[1].pick_class, 5);
  EXPECT_TRUE(in.items()[1].stackable);
  EXPECT_TRUE(in.bin().walls);
  ASSERT_TRUE(in.bin().cog_window);
  const CogWindow& w = *in.bin().cog_window;
  EXPECT_EQ(w.x_lo, 5000);
  EXPECT_EQ(w.x_hi, 7000);
  EXPECT_EQ(w.y_lo, 3005);
  EXPECT_EQ(w.y_hi, 4995);
  EXPECT_EQ(w.max_height_fraction, 0.5);
  const StabilityOptions& st = in.options().stability;
  EXPECT_EQ(st.level, StabilityLevel::kEquilibrium);
  EXPECT_EQ(st.com_margin, 23);  // 22.5 ticks, rounded up
  EXPECT_EQ(st.friction, 0.8);
  EXPECT_EQ(st.lateral_g, 0.2);
  EXPECT_EQ(st.lateral_margin, 0.05);
  EXPECT_TRUE(order->simulate);
  EXPECT_EQ(order->shake_g, 0.3);
  EXPECT_TRUE(in.strict_stability());
}

TEST(ParseOrder, StabilityLevels) {
  json doc = MinimalOrder();
  doc["options"] = {{"stability", "com"}};
  std::optional<Order> order = ParseOrder(doc, nullptr);
  ASSERT_TRUE(order);
  EXPECT_EQ(order->instance.options().stability.level, StabilityLevel::kCom);
  doc["options"] = {{"stability", "support"}};
  order = ParseOrder(doc, nullptr);
  ASSERT_TRUE(order);
  EXPECT_EQ(order->instance.options().stability.level, StabilityLevel::kSupport);
  const std::string levels = "/options/stability: must be one of support, com, equilibrium";
  for (json bad : {json("COM"), json("physics"), json(""), json(2), json(nullptr)}) {
    doc["options"] = {{"stability", bad}};
    EXPECT_EQ(OnlyError(doc), levels) << bad.dump();
  }
}

// com_margin is in mm whatever `units` says; ticks are rounded up.
TEST(ParseOrder, ComMarginIsMillimetresInEveryUnit) {
  struct Case {
    const char* units;
    double size;  // bin and item edge, chosen to fix the tick grid
    double margin_mm;
    Length ticks;
  };
  for (const Case& c : {Case{"mm", 10, 5, 5}, Case{"mm", 10.5, 5, 50}, Case{"mm", 10, 0.2, 1},
                        Case{"cm", 10, 5, 1}, Case{"cm", 10.1, 5, 5}, Case{"m", 1.5, 5, 1},
                        Case{"m", 1.001, 5, 5}, Case{"in", 10, 25.4, 1}, Case{"in", 10.5, 5, 2},
                        Case{"mm", 10, 0, 0}, Case{"mm", 10, 1000, 1000}}) {
    json doc = MinimalOrder();
    doc["units"] = c.units;
    doc["bin"]["size"] = {c.size, 10, 10};
    doc["options"] = {{"com_margin", c.margin_mm}};
    ValidationErrors errors;
    std::optional<Order> order = ParseOrder(doc, &errors);
    ASSERT_TRUE(order) << errors.Summary();
    EXPECT_EQ(order->instance.options().stability.com_margin, c.ticks)
        << c.units << " " << c.size << " " << c.margin_mm;
  }
}

TEST(ParseOrder, StabilityOptionBounds) {
  auto with = [](const char* key, json value) {
    json doc = MinimalOrder();
    doc["options"][key] = std::move(value);
    return doc;
  };
  const std::string margin = "/options/com_margin: must be a number in [0, 1000] (mm)";
  EXPECT_EQ(OnlyError(with("com_margin", -0.01)), margin);
  EXPECT_EQ(OnlyError(with("com_margin", 1000.5)), margin);
  EXPECT_EQ(OnlyError(with("com_margin", "5")), margin);
  const std::string friction = "/options/friction: must be a number in (0, 2]";
  EXPECT_EQ(OnlyError(with("friction", 0)), friction);
  EXPECT_EQ(OnlyError(with("friction", -0.5)), friction);
  EXPECT_EQ(OnlyError(with("friction", 2.01)), friction);
  EXPECT_EQ(OnlyError(with("friction", true)), friction);
  const std::string lateral = "/options/lateral_g: must be a number in [0, 1]";
  EXPECT_EQ(OnlyError(with("lateral_g", -0.1)), lateral);
  EXPECT_EQ(OnlyError(with("lateral_g", 1.5)), lateral);
  EXPECT_EQ(OnlyError(with("lateral_g", nullptr)), lateral);
  const std::string reserve = "/options/lateral_margin: must be a number in [0, 1]";
  EXPECT_EQ(OnlyError(with("lateral_margin", -0.01)), reserve);
  EXPECT_EQ(OnlyError(with("lateral_margin", 1.01)), reserve);
  EXPECT_EQ(OnlyError(with("lateral_margin", "0.1")), reserve);
  EXPECT_EQ(OnlyError(with("simulate", "yes")), "/options/simulate: must be true or false");
  EXPECT_EQ(OnlyError(with("simulate", 1)), "/options/simulate: must be true or false");
  const std::string shake = "/options/shake_g: must be a number in [0, 1]";
  EXPECT_EQ(OnlyError(with("shake_g", -0.2)), shake);
  EXPECT_EQ(OnlyError(with("shake_g", 1.01)), shake);
  EXPECT_EQ(OnlyError(with("shake_g", "0.2")), shake);
  // The bounds themselves are valid.
  for (auto [key, value] : {std::pair<const char*, double>{"com_margin", 0},
                            {"com_margin", 1000},
                            {"friction", 2},
                            {"friction", 1e-9},
                            {"lateral_g", 0},
                            {"lateral_g", 1},
                            {"lateral_margin", 0},
                            {"lateral_margin", 1},
                            {"shake_g", 0},
                            {"shake_g", 1}}) {
    ValidationErrors errors;
    EXPECT_TRUE(ParseOrder(with(key, value), &errors)) << key << ": " << errors.Summary();
  }
}

TEST(ParseOrder, StabilityItemFields) {
  auto with = [](const char* key, json value) {
    json doc = MinimalOrder();
    doc["items"][0][key] = std::move(value);
    return doc;
  };
  EXPECT_EQ(OnlyError(with("max_load", -1)), "/items/0/max_load: must be a number >= 0");
  EXPECT_EQ(OnlyError(with("max_load", "heavy")), "/items/0/max_load: must be a number >= 0");
  const std::string pick = "/items/0/pick_class: must be an integer in [1, 5]";
  EXPECT_EQ(OnlyError(with("pick_class", 0)), pick);
  EXPECT_EQ(OnlyError(with("pick_class", 6)), pick);
  EXPECT_EQ(OnlyError(with("pick_class", 2.5)), pick);
  EXPECT_EQ(OnlyError(with("pick_class", "1")), pick);
  EXPECT_EQ(OnlyError(with("stackable", 0)), "/items/0/stackable: must be true or false");
  std::optional<Order> order = ParseOrder(with("max_load", 0), nullptr);
  ASSERT_TRUE(order);
  EXPECT_EQ(order->instance.items()[0].max_load, 0);
  EXPECT_TRUE(order->instance.strict_stability());
  order = ParseOrder(with("pick_class", 1.0), nullptr);  // a whole float is an integer
  ASSERT_TRUE(order);
  EXPECT_EQ(order->instance.items()[0].pick_class, 1);
}

TEST(ParseOrder, BinStabilityFields) {
  auto with = [](const char* key, json value) {
    json doc = MinimalOrder();
    doc["bin"][key] = std::move(value);
    return doc;
  };
  EXPECT_EQ(OnlyError(with("walls", "no")), "/bin/walls: must be true or false");
  EXPECT_EQ(OnlyError(with("cog_window", {1, 2})), "/bin/cog_window: must be an object");
  EXPECT_EQ(OnlyError(with("cog_window", {{"x", {2, 8}}})), "/bin/cog_window/y: is required");
  EXPECT_EQ(OnlyError(with("cog_window", {{"y", {2, 8}}})), "/bin/cog_window/x: is required");
  auto window = [&](json x, json y) { return with("cog_window", {{"x", x}, {"y", y}}); };
  const std::string pair = "/bin/cog_window/x: must be an array [lo, hi] of 2 numbers";
  EXPECT_EQ(OnlyError(window({2}, {2, 8})), pair);
  EXPECT_EQ(OnlyError(window({2, 3, 4}, {2, 8})), pair);
  EXPECT_EQ(OnlyError(window(5, {2, 8})), pair);
  EXPECT_EQ(OnlyError(window({2, "8"}, {2, 8})), "/bin/cog_window/x/1: must be a number");
  EXPECT_EQ(OnlyError(window({-1, 8}, {2, 8})),
            "/bin/cog_window/x/0: must be in [0, 10] (inside the bin)");
  EXPECT_EQ(OnlyError(window({2, 8}, {2, 10.5})),
            "/bin/cog_window/y/1: must be in [0, 10] (inside the bin)");
  EXPECT_EQ(OnlyError(window({6, 4}, {2, 8})), "/bin/cog_window/x: must have lo <= hi");
  json doc = window({2, 8}, {2, 8});
  const std::string fraction = "/bin/cog_window/max_height_fraction: must be a number in (0, 1]";
  for (json bad : {json(0), json(-0.5), json(1.5), json("half")}) {
    doc["bin"]["cog_window"]["max_height_fraction"] = bad;
    EXPECT_EQ(OnlyError(doc), fraction) << bad.dump();
  }
  // The bin's edges and a single grid point are windows; defaults: fraction 1.
  doc = window({0, 10}, {4, 4});
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  const CogWindow& w = *order->instance.bin().cog_window;
  EXPECT_EQ((std::array<Length, 4>{w.x_lo, w.x_hi, w.y_lo, w.y_hi}),
            (std::array<Length, 4>{0, 10, 4, 4}));
  EXPECT_EQ(w.max_height_fraction, 1);
  EXPECT_FALSE(order->instance.strict_stability());
}

// lo rounds up and hi down to the tick grid, so the window used lies inside the one asked for;
// a window with no grid point in it is an error.
TEST(ParseOrder, CogWindowOnTheTickGrid) {
  json doc = MinimalOrder();  // integers: 1 tick per mm
  doc["bin"]["cog_window"] = {{"x", {2.2, 7.8}}, {"y", {3, 3.5}}};
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  const CogWindow& w = *order->instance.bin().cog_window;
  EXPECT_EQ((std::array<Length, 4>{w.x_lo, w.x_hi, w.y_lo, w.y_hi}),
            (std::array<Length, 4>{3, 7, 3, 3}));
  doc["bin"]["cog_window"] = {{"x", {2.2, 2.8}}, {"y", {3.1, 3.9}}};
  EXPECT_EQ(ErrorsOf(doc),
            (std::vector<std::string>{"/bin/cog_window/x: holds no point of the 1 mm grid",
                                      "/bin/cog_window/y: holds no point of the 1 mm grid"}));
  doc["units"] = "cm";
  doc["bin"]["size"] = {10.5, 10, 10};  // 10 ticks per cm
  doc["bin"]["cog_window"] = {{"x", {2.22, 2.28}}, {"y", {3, 3}}};
  EXPECT_EQ(OnlyError(doc), "/bin/cog_window/x: holds no point of the 0.1 cm grid");
}

// The simulation's cost grows with the units in a bin: an order to simulate is bounded.
TEST(ParseOrder, SimulateIsBoundedInUnits) {
  json doc = MinimalOrder();
  doc["options"]["simulate"] = true;
  doc["items"][0]["quantity"] = 5000;
  ValidationErrors errors;
  EXPECT_TRUE(ParseOrder(doc, &errors)) << errors.Summary();
  doc["items"][0]["quantity"] = 5001;
  EXPECT_EQ(OnlyError(doc), "/options/simulate: an order to simulate holds at most 5000 units");
  doc["options"]["simulate"] = false;
  EXPECT_TRUE(ParseOrder(doc, &errors)) << errors.Summary();
}

TEST(ParseOrder, StabilityErrorsAreAllReported) {
  json doc = MinimalOrder();
  doc["items"][0]["pick_class"] = 9;
  doc["items"][0]["max_load"] = -1;
  doc["bin"]["walls"] = 1;
  doc["options"] = {{"stability", "x"}, {"friction", 0}, {"shake_g", 2}};
  EXPECT_EQ(ErrorsOf(doc),
            (std::vector<std::string>{
                "/bin/walls: must be true or false", "/items/0/max_load: must be a number >= 0",
                "/items/0/pick_class: must be an integer in [1, 5]",
                "/options/stability: must be one of support, com, equilibrium",
                "/options/friction: must be a number in (0, 2]",
                "/options/shake_g: must be a number in [0, 1]"}));
}

// The core names the field it rejects; only the api layer knows the wire format's pointers.
TEST(BuilderFields, BecomeJsonPointers) {
  using Part = InstanceField::Part;
  EXPECT_EQ(PointerOf({Part::kBinSize, -1, 2, ""}), "/bin/size/2");
  EXPECT_EQ(PointerOf({Part::kBinMaxWeight, -1, -1, ""}), "/bin/max_weight");
  EXPECT_EQ(PointerOf({Part::kItems, -1, -1, ""}), "/items");
  EXPECT_EQ(PointerOf({Part::kItemSize, 3, 1, ""}), "/items/3/size/1");
  EXPECT_EQ(PointerOf({Part::kItemQuantity, 4, -1, ""}), "/items/4/quantity");
  EXPECT_EQ(PointerOf({Part::kItemWeight, 5, -1, ""}), "/items/5/weight");
  EXPECT_EQ(PointerOf({Part::kOptionMinSupport, -1, -1, ""}), "/options/min_support");
  EXPECT_EQ(PointerOf({Part::kItemMaxLoad, 6, -1, ""}), "/items/6/max_load");
  EXPECT_EQ(PointerOf({Part::kItemPickClass, 7, -1, ""}), "/items/7/pick_class");
  EXPECT_EQ(PointerOf({Part::kBinCogWindow, -1, -1, ""}), "/bin/cog_window");
  EXPECT_EQ(PointerOf({Part::kOptionComMargin, -1, -1, ""}), "/options/com_margin");
  EXPECT_EQ(PointerOf({Part::kOptionFriction, -1, -1, ""}), "/options/friction");
  EXPECT_EQ(PointerOf({Part::kOptionLateralG, -1, -1, ""}), "/options/lateral_g");
  EXPECT_EQ(PointerOf({Part::kOptionLateralMargin, -1, -1, ""}), "/options/lateral_margin");
  EXPECT_EQ(PointerOf({}), "");
}

TEST(BuilderFields, ABuilderRejectionIsReportedAtItsPointer) {
  // An item edge on the grid beyond kMaxTicks passes the api's own checks (extent <= 1e6 in
  // user units) only with a fine grid, so drive the builder directly and map its field.
  InstanceBuilder builder;
  builder.SetBin({{10, 10, 10}});
  builder.AddItem({"a", {1, 1, 1}, 1, 0, Rotation::kAny});
  builder.AddItem({"b", {1, kMaxTicks + 1, 1}, 1, 0, Rotation::kAny});
  InstanceField field;
  Result<Instance> built = std::move(builder).Build(&field);
  ASSERT_FALSE(built.ok());
  EXPECT_EQ(PointerOf(field), "/items/1/size/1");
  EXPECT_EQ(field.problem, "must be in (0, " + std::to_string(kMaxTicks) + "] ticks");
  EXPECT_EQ(built.status().message().find('/'), std::string::npos) << built.status().message();
}

}  // namespace
}  // namespace jp::api

namespace jp::api {
namespace {

TEST(ParseOrder, LayeredOptions) {
  json doc = MinimalOrder();
  doc["planner"] = "layered";
  doc["units"] = "cm";
  doc["options"] = {{"layered",
                     {{"height_tolerance", 15},  // mm: 1.5 cm
                      {"layer_fill", 0.8},
                      {"variants", {"sort-weight", "turn-pallet"}},
                      {"whole_order_jampack", false}}}};
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->planner, Planner::kLayered);
  const double ticks_per_mm = TicksPerMm(*order);
  EXPECT_EQ(order->layered.height_tolerance, static_cast<Length>(std::floor(15 * ticks_per_mm)));
  EXPECT_EQ(order->layered.layer_fill, 0.8);
  EXPECT_EQ(order->layered.variants, kLayeredSortWeight | kLayeredRotatePallet);
  EXPECT_FALSE(order->layered.whole_order_jampack);
  // Defaults.
  std::optional<Order> plain = ParseOrder(MinimalOrder(), nullptr);
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->layered.height_tolerance, 0);
  EXPECT_EQ(plain->layered.layer_fill, 0.7);
  EXPECT_EQ(plain->layered.variants, kLayeredAllFamilies);
  EXPECT_TRUE(plain->layered.whole_order_jampack);
}

TEST(ParseOrder, HeightmapOptions) {
  json doc = MinimalOrder();
  doc["planner"] = "heightmap";
  doc["units"] = "cm";
  doc["options"] = {{"heightmap", {{"resolution", 5}, {"candidates", 20}, {"c", 2}, {"beta", 0}}}};
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->planner, Planner::kHeightmap);
  EXPECT_EQ(order->heightmap.resolution, static_cast<Length>(std::ceil(5 * TicksPerMm(*order))));
  EXPECT_EQ(order->heightmap.candidates, 20);
  EXPECT_EQ(order->heightmap.c, 2);
  EXPECT_EQ(order->heightmap.beta, 0);
  std::optional<Order> plain = ParseOrder(MinimalOrder(), nullptr);
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->heightmap.resolution, 0);  // automatic
  EXPECT_EQ(plain->heightmap.candidates, 100);
  EXPECT_EQ(plain->heightmap.c, 1);
  EXPECT_EQ(plain->heightmap.beta, 10);
}

TEST(ParseOrder, HeightmapOptionsOutOfBoundsNameTheField) {
  auto with = [](json heightmap) {
    json doc = MinimalOrder();
    doc["options"] = {{"heightmap", std::move(heightmap)}};
    return doc;
  };
  EXPECT_EQ(OnlyError(with({{"resolution", -1}})),
            "/options/heightmap/resolution: must be a number in [0, 1000] (mm; 0: automatic)");
  EXPECT_EQ(OnlyError(with({{"candidates", 0}})),
            "/options/heightmap/candidates: must be an integer in [1, 10000]");
  EXPECT_EQ(OnlyError(with({{"candidates", 2.5}})),
            "/options/heightmap/candidates: must be an integer in [1, 10000]");
  EXPECT_EQ(OnlyError(with({{"c", 1001}})), "/options/heightmap/c: must be a number in [0, 1000]");
  EXPECT_EQ(OnlyError(with({{"beta", "x"}})),
            "/options/heightmap/beta: must be a number in [0, 1000]");
}

TEST(ParseOrder, QuasiOnlineOptions) {
  json doc = MinimalOrder();
  doc["planner"] = "quasi-online";
  doc["options"] = {
      {"quasi_online", {{"lookahead", 3}, {"decision_budget_ms", 250}, {"window_units", 9}}}};
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->planner, Planner::kQuasiOnline);
  EXPECT_EQ(order->quasi_online.lookahead, 3);
  EXPECT_EQ(order->quasi_online.decision_budget, std::chrono::milliseconds(250));
  EXPECT_EQ(order->quasi_online.window_units, 9);
  std::optional<Order> plain = ParseOrder(MinimalOrder(), nullptr);
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->quasi_online.lookahead, 1);
  EXPECT_EQ(plain->quasi_online.decision_budget, std::chrono::milliseconds(100));
  EXPECT_EQ(plain->quasi_online.window_units, 0);
}

TEST(ParseOrder, QuasiOnlineOptionsOutOfBoundsNameTheField) {
  auto with = [](json quasi_online) {
    json doc = MinimalOrder();
    doc["options"] = {{"quasi_online", std::move(quasi_online)}};
    return doc;
  };
  EXPECT_EQ(OnlyError(with({{"lookahead", 11}})),
            "/options/quasi_online/lookahead: must be an integer in [0, 10]");
  EXPECT_EQ(OnlyError(with({{"lookahead", -1}})),
            "/options/quasi_online/lookahead: must be an integer in [0, 10]");
  EXPECT_EQ(OnlyError(with({{"decision_budget_ms", 0}})),
            "/options/quasi_online/decision_budget_ms: must be an integer in [1, 60000]");
  EXPECT_EQ(OnlyError(with({{"decision_budget_ms", 60001}})),
            "/options/quasi_online/decision_budget_ms: must be an integer in [1, 60000]");
  EXPECT_EQ(OnlyError(with({{"window_units", 1.5}})),
            "/options/quasi_online/window_units: must be an integer in [0, 10000]");
  EXPECT_EQ(OnlyError(with({{"window_units", 10001}})),
            "/options/quasi_online/window_units: must be an integer in [0, 10000]");
  EXPECT_EQ(OnlyError(with("fast")), "/options/quasi_online: must be an object");
}

TEST(ParseOrder, LayeredOptionsOutOfBoundsNameTheField) {
  auto with = [](json layered) {
    json doc = MinimalOrder();
    doc["options"] = {{"layered", std::move(layered)}};
    return doc;
  };
  EXPECT_EQ(OnlyError(with({{"height_tolerance", -1}})),
            "/options/layered/height_tolerance: must be a number in [0, 1000] (mm)");
  EXPECT_EQ(OnlyError(with({{"height_tolerance", 1001}})),
            "/options/layered/height_tolerance: must be a number in [0, 1000] (mm)");
  EXPECT_EQ(OnlyError(with({{"layer_fill", 0}})),
            "/options/layered/layer_fill: must be a number in (0, 1]");
  EXPECT_EQ(OnlyError(with({{"layer_fill", 1.5}})),
            "/options/layered/layer_fill: must be a number in (0, 1]");
  EXPECT_EQ(OnlyError(with({{"variants", "all"}})),
            "/options/layered/variants: must be an array of variant family names");
  const std::string bad = OnlyError(with({{"variants", {"sort-area", "sideways"}}}));
  EXPECT_EQ(bad.rfind("/options/layered/variants/1: must be one of sort-area, ", 0), 0u) << bad;
  EXPECT_EQ(OnlyError(with({{"whole_order_jampack", 1}})),
            "/options/layered/whole_order_jampack: must be true or false");
  EXPECT_EQ(OnlyError(with(json(3))), "/options/layered: must be an object");
}

}  // namespace
}  // namespace jp::api

namespace jp::api {
namespace {

// items[].shape (issue 10, irregular items).
json ShapedOrder(const std::string& shape) {
  return json::parse(R"({"bin": {"size": [300, 200, 150]},
                         "items": [{"sku": "C", "quantity": 2, "shape": )" +
                     shape + "}]}");
}

TEST(ParseOrderShape, ACylinderBecomesAVoxelModelPlannedByTheHeightmap) {
  ValidationErrors errors;
  std::optional<Order> order =
      ParseOrder(ShapedOrder(R"({"primitive": "cylinder", "radius": 30, "height": 60})"), &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->planner, Planner::kHeightmap);  // the default for shaped orders
  EXPECT_EQ(order->ticks_per_unit, 10);            // 6.7 mm voxels are 67 ticks
  const ItemType& item = order->instance.items()[0];
  ASSERT_TRUE(item.shape);
  EXPECT_EQ(item.shape->voxel, 67);
  EXPECT_EQ(item.size, item.shape->poses[0].Extent(67));
  EXPECT_EQ(item.rotation, Rotation::kNone);
  // pi 30^2 60 mm^3 over 6.7^3 mm^3: about 565 voxels, within the rounding of a coarse grid.
  EXPECT_NEAR(item.shape->poses[0].voxels / 565.6, 1.0, 0.15);
}

TEST(ParseOrderShape, AnObjMeshIsDecodedAndVoxelized) {
  json doc = ShapedOrder(
      R"({"mesh": {"format": "obj", "data": "diAwIDAgMAp2IDIwIDAgMAp2IDAgMjAgMAp2IDIwIDIwIDAKdiAwIDAgMjAKdiAyMCAwIDIwCnYgMCAyMCAyMAp2IDIwIDIwIDIwCmYgMSAzIDIKZiAyIDMgNApmIDUgNiA3CmYgNiA4IDcKZiAxIDIgNQpmIDIgNiA1CmYgMyA3IDQKZiA0IDcgOApmIDEgNSAzCmYgMyA1IDcKZiAyIDQgNgpmIDQgOCA2Cg=="}})");
  doc["options"] = {{"voxel_mm", 2}};
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  const ItemType& item = order->instance.items()[0];
  ASSERT_TRUE(item.shape);
  EXPECT_EQ(item.shape->kind, "mesh");
  EXPECT_EQ(item.shape->poses[0].voxels, 1000);  // a 20 mm cube in 2 mm voxels
}

TEST(ParseOrderShape, NamesTheFieldOfEveryUnsupportedCombination) {
  const std::string cylinder = R"({"primitive": "cylinder", "radius": 30, "height": 60})";
  json jampack = ShapedOrder(cylinder);
  jampack["planner"] = "jampack";
  EXPECT_EQ(OnlyError(jampack).substr(0, 9), "/planner:");
  json equilibrium = ShapedOrder(cylinder);
  equilibrium["options"] = {{"stability", "equilibrium"}};
  EXPECT_EQ(OnlyError(equilibrium).substr(0, 19), "/options/stability:");
  json sized = ShapedOrder(cylinder);
  sized["items"][0]["size"] = {1, 2, 3};
  EXPECT_EQ(OnlyError(sized), "/items/0/size: must be omitted for an item with a shape");
  json window = ShapedOrder(cylinder);
  window["bin"]["cog_window"] = {{"x", {0, 300}}, {"y", {0, 200}}};
  EXPECT_EQ(OnlyError(window), "/bin/cog_window: is not offered for items with a shape");
  json picked = ShapedOrder(cylinder);
  picked["items"][0]["pick_class"] = 2;
  EXPECT_EQ(OnlyError(picked), "/items/0/pick_class: is not offered in orders with shaped items");
  json voxel = ShapedOrder(cylinder);
  voxel["options"] = {{"voxel_mm", 0.1}};
  EXPECT_EQ(OnlyError(voxel).substr(0, 18), "/options/voxel_mm:");
  EXPECT_EQ(OnlyError(ShapedOrder(R"({"primitive": "cone", "radius": 3})")).substr(0, 27),
            "/items/0/shape/primitive: m");
  EXPECT_EQ(OnlyError(ShapedOrder(R"({"primitive": "torus", "radius": 3, "tube": 5})")),
            "/items/0/shape/tube: must be less than radius");
  EXPECT_EQ(OnlyError(ShapedOrder(R"({"mesh": {"format": "stl", "data": "a$k="}})")),
            "/items/0/shape/mesh/data: must be base64 (RFC 4648 alphabet)");
  EXPECT_EQ(OnlyError(ShapedOrder(R"({"primitive": "sphere", "radius": 3000})")).substr(0, 15),
            "/items/0/shape:");  // 896 voxels across: past the bound
}

}  // namespace
}  // namespace jp::api

namespace jp::api {
namespace {

TEST(ParseOrderShape, BoundsTheVoxelWorkOfAnOrder) {
  json doc = json::parse(R"({"bin": {"size": [2000, 2000, 2000]}, "items": []})");
  // 64 cylinders of 600 mm at 6.7 mm voxels: about 90^3 x 34 tests each, past 2^27 together.
  for (int k = 0; k < 64; ++k) {
    doc["items"].push_back(
        {{"sku", "c" + std::to_string(k)},
         {"shape", {{"primitive", "cylinder"}, {"radius", 200}, {"height", 200}}}});
  }
  const std::vector<std::string> errors = ErrorsOf(doc);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors.front().find("more voxels than an order may"), std::string::npos)
      << errors.front();
}

// options.buffer: a fraction in [0, 0.5], offered by every planner.
TEST(ParseOrder, Buffer) {
  json doc = MinimalOrder();
  doc["options"] = {{"buffer", 0.1}};
  std::optional<Order> order = ParseOrder(doc, nullptr);
  ASSERT_TRUE(order);
  EXPECT_EQ(order->instance.options().buffer, 0.1);
  EXPECT_EQ(ParseOrder(MinimalOrder(), nullptr)->instance.options().buffer, 0);

  const std::string range = "/options/buffer: must be a number in [0, 0.5]";
  for (json bad : {json(-0.01), json(0.51), json("0.1"), json(nullptr)}) {
    doc["options"] = {{"buffer", bad}};
    EXPECT_EQ(OnlyError(doc), range);
  }
  for (const char* planner :
       {"jampack", "ep-ffd", "auto", "layered", "heightmap", "quasi-online"}) {
    doc = MinimalOrder();
    doc["planner"] = planner;
    doc["options"] = {{"buffer", 0.5}};
    EXPECT_TRUE(ParseOrder(doc, nullptr)) << planner;
  }
}

// options.cell: a reference cell's name or a stored cell's id (resolved later, by the
// worker); refused by planners that do not consult its reach.
TEST(ParseOrder, Cell) {
  json doc = MinimalOrder();
  EXPECT_EQ(ParseOrder(doc, nullptr)->cell, "");
  doc["options"] = {{"cell", "kr150r3100-2"}};
  std::optional<Order> order = ParseOrder(doc, nullptr);
  ASSERT_TRUE(order);
  EXPECT_EQ(order->cell, "kr150r3100-2");
  doc["options"] = {{"cell", "c0123456789abcdef0123456789abcdef"}};
  EXPECT_EQ(ParseOrder(doc, nullptr)->cell, "c0123456789abcdef0123456789abcdef");
  for (const char* bad : {"kr6", "c0123", "C0123456789ABCDEF0123456789ABCDEF"}) {
    doc["options"] = {{"cell", bad}};
    EXPECT_EQ(OnlyError(doc),
              "/options/cell: must be one of kr120r2500pro, kr150r3100-2 (the reference cells) "
              "or a stored cell's id (POST /v1/cells)")
        << bad;
  }
  doc["options"] = {{"cell", 3}};
  EXPECT_EQ(ErrorsOf(doc).size(), 1u);
  doc["planner"] = "layered";
  doc["options"] = {{"cell", "kr120r2500pro"}};
  EXPECT_EQ(OnlyError(doc),
            "/options/cell: is not consulted by the layered planner yet; use jampack, ep-ffd or "
            "auto");
}

// items[].allowed_vertical: the axes that may stand vertical; it narrows rotation any (or
// absent), upright takes only ["z"], none none; an empty or bad set is a 422 at the field.
TEST(ParseOrderAllowedVertical, ReadsTheSetAndRefusesConflicts) {
  json doc = MinimalOrder();
  ValidationErrors errors;
  std::optional<Order> plain = ParseOrder(doc, &errors);
  ASSERT_TRUE(plain) << errors.Summary();
  EXPECT_EQ(plain->instance.items()[0].allowed_vertical, kAnyAxisVertical);
  doc["items"][0]["allowed_vertical"] = {"y", "x"};
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->instance.items()[0].allowed_vertical, 0b011);
  doc["items"][0]["rotation"] = "any";
  ASSERT_TRUE(ParseOrder(doc, &errors)) << errors.Summary();
  const std::string set =
      "/items/0/allowed_vertical: must be a non-empty array of distinct axes "
      "\"x\", \"y\", \"z\"";
  for (json bad :
       {json::array(), json{"x", "x"}, json{"w"}, json{1}, json("z"), json{"x", "y", "z", "x"}}) {
    doc["items"][0]["allowed_vertical"] = bad;
    EXPECT_EQ(OnlyError(doc), set) << bad.dump();
  }
  doc["items"][0]["rotation"] = "upright";
  doc["items"][0]["allowed_vertical"] = {"z"};
  order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->instance.items()[0].allowed_vertical, 0b100);
  doc["items"][0]["allowed_vertical"] = {"x", "z"};
  EXPECT_EQ(OnlyError(doc), "/items/0/allowed_vertical: with rotation \"upright\" must be [\"z\"]");
  doc["items"][0]["rotation"] = "none";
  doc["items"][0]["allowed_vertical"] = {"z"};
  EXPECT_EQ(OnlyError(doc), "/items/0/allowed_vertical: cannot be combined with rotation \"none\"");
  json shaped = ShapedOrder(R"({"primitive": "cylinder", "radius": 30, "height": 60})");
  shaped["items"][0]["allowed_vertical"] = {"z"};
  EXPECT_EQ(OnlyError(shaped),
            "/items/0/allowed_vertical: must be omitted for an item with a shape");
}

// options.objective: min_bins (default) or max_volume, which jampack and ep-ffd offer.
TEST(ParseOrderObjective, ReadsItAndRefusesPlannersWithoutIt) {
  json doc = MinimalOrder();
  ValidationErrors errors;
  EXPECT_EQ(ParseOrder(doc, &errors)->objective, Objective::kMinBins);
  doc["options"] = {{"objective", "max_volume"}};
  for (const char* planner : {"jampack", "ep-ffd"}) {
    doc["planner"] = planner;
    std::optional<Order> order = ParseOrder(doc, &errors);
    ASSERT_TRUE(order) << errors.Summary();
    EXPECT_EQ(order->objective, Objective::kMaxVolume);
  }
  doc["planner"] = "layered";
  EXPECT_EQ(OnlyError(doc),
            "/options/objective: max_volume is offered by the jampack and ep-ffd planners only, "
            "not by layered");
  doc["planner"] = "jampack";
  doc["options"]["objective"] = "max_weight";
  EXPECT_EQ(OnlyError(doc).rfind("/options/objective: must be one of", 0), 0u) << OnlyError(doc);
}

}  // namespace
}  // namespace jp::api

namespace jp::api {
namespace {

TEST(ParseOrder, ReadsTheSearchQualityAndTimeBudget) {
  ValidationErrors errors;
  std::optional<Order> plain = ParseOrder(MinimalOrder(), &errors);
  ASSERT_TRUE(plain) << errors.Summary();
  EXPECT_FALSE(plain->quality.has_value());  // the caller's default then
  EXPECT_EQ(plain->search_time.count(), 0);
  for (auto [name, quality] : {std::pair<const char*, Quality>{"fast", Quality::kFast},
                               {"balanced", Quality::kBalanced},
                               {"best", Quality::kBest}}) {
    json doc = MinimalOrder();
    doc["options"] = {{"quality", name}, {"time_budget_ms", 250}};
    std::optional<Order> order = ParseOrder(doc, &errors);
    ASSERT_TRUE(order) << errors.Summary();
    EXPECT_EQ(order->quality, quality) << name;
    EXPECT_EQ(order->search_time.count(), 250);
  }
}

TEST(ParseOrder, RejectsAnUnknownQualityOrABudgetOutOfRange) {
  auto with = [](const char* key, const json& value) {
    json doc = MinimalOrder();
    doc["options"] = {{key, value}};
    return doc;
  };
  const std::string quality = "/options/quality: must be one of fast, balanced, best";
  EXPECT_EQ(OnlyError(with("quality", "quick")), quality);
  EXPECT_EQ(OnlyError(with("quality", "Fast")), quality);
  EXPECT_EQ(OnlyError(with("quality", 1)), quality);
  const std::string budget = "/options/time_budget_ms: must be an integer in [1, 600000] (ms)";
  EXPECT_EQ(OnlyError(with("time_budget_ms", 0)), budget);
  EXPECT_EQ(OnlyError(with("time_budget_ms", 600001)), budget);
  EXPECT_EQ(OnlyError(with("time_budget_ms", 1.5)), budget);
  EXPECT_EQ(OnlyError(with("time_budget_ms", "100")), budget);
  ValidationErrors errors;
  EXPECT_TRUE(ParseOrder(with("time_budget_ms", 600000), &errors)) << errors.Summary();
  EXPECT_TRUE(ParseOrder(with("time_budget_ms", 1), &errors)) << errors.Summary();
}

}  // namespace
}  // namespace jp::api
