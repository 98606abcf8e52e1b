// VMAC order.xml / packlist.xml: the competition's files parse, a plan's pack list reads back,
// bad XML is refused at the element path, and the competition's reference score.
#include "api/vmac_xml.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/optimize.h"
#include "core/score/pallet_score.h"

namespace jp::api {
namespace {

using nlohmann::json;

std::string ReadData(const std::string& name) {
  std::ifstream in(std::string(JP_SOURCE_DIR) + "/tests/data/vmac/" + name, std::ios::binary);
  EXPECT_TRUE(in) << name;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Order ParseVmacOrder(const std::string& xml) {
  ValidationErrors errors;
  std::optional<json> doc = VmacOrderToJson(xml, &errors);
  EXPECT_TRUE(doc) << errors.Summary();
  if (!doc) return {};
  std::optional<Order> order = ParseOrder(*doc, &errors);
  EXPECT_TRUE(order) << errors.Summary();
  return order ? std::move(*order) : Order{};
}

// The errors of converting `xml`, as "path: message".
ValidationErrors OrderErrors(const std::string& xml, const OrderLimits& limits = {}) {
  ValidationErrors errors;
  EXPECT_FALSE(VmacOrderToJson(xml, &errors, limits));
  return errors;
}

bool HasError(const ValidationErrors& errors, const std::string& path, const std::string& part) {
  return std::any_of(errors.errors.begin(), errors.errors.end(), [&](const FieldError& e) {
    return e.pointer == path && e.message.find(part) != std::string::npos;
  });
}

// A small order.xml with one line per (id, length, width, height, grams, barcodes).
std::string SmallOrderXml(const std::string& lines, const std::string& pallet_extra = "") {
  return "<Message><PalletInit><Pallets><Pallet><PalletNumber>1</PalletNumber>"
         "<Dimensions><Length>1200</Length><Width>800</Width><MaxLoadHeight>1000</MaxLoadHeight>"
         "<MaxLoadWeight>500000</MaxLoadWeight></Dimensions>" +
         pallet_extra + "</Pallet></Pallets></PalletInit><Order><ID>7</ID><OrderLines>" + lines +
         "</OrderLines></Order></Message>";
}

std::string Line(const std::string& id, const std::string& dims, int boxes) {
  std::string codes;
  for (int i = 0; i < boxes; ++i)
    codes += "<Barcode>" + id + "-" + std::to_string(i) + "</Barcode>";
  return "<OrderLine><Article><ID>" + id + "</ID><Description>d" + id + "</Description>" + dims +
         "<Weight>1500</Weight></Article><Barcodes>" + codes + "</Barcodes></OrderLine>";
}
const std::string kDims = "<Length>400</Length><Width>300</Width><Height>200</Height>";

TEST(LooksLikeXml, FirstNonBlankCharacter) {
  EXPECT_TRUE(LooksLikeXml("<Message/>"));
  EXPECT_TRUE(LooksLikeXml(" \n\t<?xml version=\"1.0\"?><a/>"));
  EXPECT_TRUE(LooksLikeXml("\xEF\xBB\xBF<a/>"));
  EXPECT_FALSE(LooksLikeXml("{\"bin\": {}}"));
  EXPECT_FALSE(LooksLikeXml("   "));
  EXPECT_FALSE(LooksLikeXml(""));
}

TEST(VmacOrderToJson, Challenge2BecomesAPalletOrder) {
  ValidationErrors errors;
  std::optional<json> doc = VmacOrderToJson(ReadData("Challenge2.order.xml"), &errors);
  ASSERT_TRUE(doc) << errors.Summary();
  EXPECT_EQ((*doc)["units"], "mm");
  EXPECT_EQ((*doc)["planner"], "auto");  // the layered palletizer takes part
  EXPECT_EQ((*doc)["order_id"], "1");
  EXPECT_EQ((*doc)["bin"]["kind"], "pallet");
  EXPECT_EQ((*doc)["bin"]["size"], json({406, 305, 406}));
  EXPECT_DOUBLE_EQ((*doc)["bin"]["max_weight"].get<double>(), 166.667);
  EXPECT_EQ((*doc)["bin"]["overhang"], json({0, 0}));
  const json& items = (*doc)["items"];
  ASSERT_EQ(items.size(), 16u);
  const json& first = items[0];
  EXPECT_EQ(first["sku"], "83774");
  EXPECT_EQ(first["size"], json({132, 43, 41}));
  EXPECT_DOUBLE_EQ(first["weight"].get<double>(), 0.5);
  EXPECT_EQ(first["rotation"], "upright");
  EXPECT_EQ(first["quantity"], 10);
  EXPECT_EQ(first["barcodes"].size(), 10u);
  EXPECT_EQ(first["barcodes"][0], "000183774001");
  EXPECT_EQ(first["article"], json({{"id", "83774"},
                                    {"description", "083774_1128_12OZ CN 12/2 FM"},
                                    {"type", "1"},
                                    {"family", "2"}}));

  const Order order = ParseVmacOrder(ReadData("Challenge2.order.xml"));
  EXPECT_EQ(order.instance.total_units(), 124);
  ASSERT_EQ(order.item_articles.size(), 16u);
  EXPECT_EQ(order.item_articles[0]->id, "83774");
  EXPECT_EQ(order.item_barcodes[0][9], "000183774010");
}

TEST(VmacOrderToJson, Challenge1Parses) {
  const Order order = ParseVmacOrder(ReadData("Challenge1.order.xml"));
  EXPECT_EQ(order.instance.items().size(), 60u);
  EXPECT_EQ(order.instance.total_units(), 247);
  for (const ItemType& item : order.instance.items()) EXPECT_EQ(item.rotation, Rotation::kUpright);
}

TEST(VmacOrderToJson, OverhangIsPerSideInMillimetres) {
  ValidationErrors errors;
  std::optional<json> doc =
      VmacOrderToJson(SmallOrderXml(Line("A", kDims, 2),
                                    "<Overhang><Length>30</Length><Width>20</Width></Overhang>"),
                      &errors);
  ASSERT_TRUE(doc) << errors.Summary();
  EXPECT_EQ((*doc)["bin"]["overhang"], json({30, 20}));
  EXPECT_EQ((*doc)["items"][0]["quantity"], 2);
  EXPECT_DOUBLE_EQ((*doc)["items"][0]["weight"].get<double>(), 1.5);
}

TEST(VmacOrderToJson, NotWellFormedIsASyntaxError) {
  for (const std::string xml :
       {"<Message><Order></Message>", "not xml at all", "<a>&undefined;</a>", ""}) {
    const ValidationErrors errors = OrderErrors(xml);
    EXPECT_TRUE(errors.syntax) << xml;
    ASSERT_FALSE(errors.errors.empty());
    EXPECT_NE(errors.errors[0].message.find("not well-formed XML"), std::string::npos);
  }
}

TEST(VmacOrderToJson, ErrorsNameTheElementPath) {
  const ValidationErrors wrong_root = OrderErrors("<Order/>");
  EXPECT_FALSE(wrong_root.syntax);
  EXPECT_TRUE(HasError(wrong_root, "/Order", "must be a Message"));

  const ValidationErrors no_width = OrderErrors(
      SmallOrderXml(Line("A", kDims, 1) + Line("B", "<Length>400</Length><Height>2</Height>", 1)));
  EXPECT_FALSE(no_width.syntax);
  EXPECT_TRUE(
      HasError(no_width, "/Message/Order/OrderLines/OrderLine[2]/Article/Width", "is required"));

  const ValidationErrors bad_number = OrderErrors(
      SmallOrderXml(Line("A", "<Length>4x0</Length><Width>300</Width><Height>-2</Height>", 1)));
  EXPECT_TRUE(HasError(bad_number, "/Message/Order/OrderLines/OrderLine[1]/Article/Length",
                       "must be a number"));
  EXPECT_TRUE(
      HasError(bad_number, "/Message/Order/OrderLines/OrderLine[1]/Article/Height", "must be > 0"));

  const ValidationErrors no_boxes = OrderErrors(SmallOrderXml(Line("A", kDims, 0)));
  EXPECT_TRUE(
      HasError(no_boxes, "/Message/Order/OrderLines/OrderLine[1]/Barcodes/Barcode", "is required"));

  const ValidationErrors repeated =
      OrderErrors(SmallOrderXml(Line("A", kDims, 1) + Line("A", kDims, 1)));
  EXPECT_TRUE(HasError(repeated, "/Message/Order/OrderLines/OrderLine[2]/Article/ID",
                       "repeats the Article ID of /Message/Order/OrderLines/OrderLine[1]"));

  const ValidationErrors no_pallet =
      OrderErrors("<Message><PalletInit><Pallets/></PalletInit><Order><OrderLines>" +
                  Line("A", kDims, 1) + "</OrderLines></Order></Message>");
  EXPECT_TRUE(HasError(no_pallet, "/Message/PalletInit/Pallets/Pallet", "is required"));

  const ValidationErrors nested = OrderErrors(SmallOrderXml(
      Line("A", "<Length>4<b>0</b></Length><Width>300</Width><Height>2</Height>", 1)));
  EXPECT_TRUE(
      HasError(nested, "/Message/Order/OrderLines/OrderLine[1]/Article/Length", "must hold text"));
}

TEST(VmacOrderToJson, InputIsBounded) {
  OrderLimits limits;
  limits.max_xml_bytes = 100;
  EXPECT_TRUE(
      HasError(OrderErrors(SmallOrderXml(Line("A", kDims, 1)), limits), "", "at most 100 bytes"));

  limits = {};
  limits.max_depth = 4;
  EXPECT_TRUE(HasError(OrderErrors(SmallOrderXml(Line("A", kDims, 1)), limits), "",
                       "nest at most 4 levels"));

  limits = {};
  limits.max_units = 3;
  const ValidationErrors too_many =
      OrderErrors(SmallOrderXml(Line("A", kDims, 2) + Line("B", kDims, 2)), limits);
  EXPECT_TRUE(
      HasError(too_many, "/Message/Order/OrderLines/OrderLine[2]/Barcodes", "at most 3 boxes"));

  limits = {};
  limits.max_item_types = 1;
  EXPECT_TRUE(
      HasError(OrderErrors(SmallOrderXml(Line("A", kDims, 1) + Line("B", kDims, 1)), limits),
               "/Message/Order/OrderLines", "at most 1 OrderLines"));

  const ValidationErrors long_id =
      OrderErrors(SmallOrderXml(Line(std::string(200, 'x'), kDims, 1)));
  EXPECT_TRUE(
      HasError(long_id, "/Message/Order/OrderLines/OrderLine[1]/Article/ID", "at most 128 bytes"));

  // A DTD (the door to entity expansion) is refused outright.
  const ValidationErrors dtd = OrderErrors("<!DOCTYPE Message [<!ENTITY a \"aaaaaaaaaa\">]>" +
                                           SmallOrderXml(Line("A", kDims, 1)));
  EXPECT_FALSE(dtd.syntax);
  EXPECT_TRUE(HasError(dtd, "", "DOCTYPE"));
}

// Every prefix of the competition's files is refused cleanly (never a crash, never accepted
// half-read): not well-formed, or well-formed but incomplete.
TEST(VmacXml, TruncatedDocumentsAreRefused) {
  const std::string order_xml = ReadData("Challenge2.order.xml");
  const std::string list_xml = ReadData("Challenge2.packlist.xml");
  const Order order = ParseVmacOrder(order_xml);
  for (std::size_t cut = 0; cut + 1 < order_xml.size(); cut += 97) {
    ValidationErrors errors;
    EXPECT_FALSE(VmacOrderToJson(order_xml.substr(0, cut), &errors)) << cut;
    EXPECT_FALSE(errors.errors.empty()) << cut;
  }
  for (std::size_t cut = 0; cut + 1 < list_xml.size(); cut += 499) {
    ValidationErrors errors;
    EXPECT_FALSE(ReadVmacPackList(order, list_xml.substr(0, cut), &errors)) << cut;
    EXPECT_FALSE(errors.errors.empty()) << cut;
  }
}

// A plan's pack list reads back as the same placements (on the half-millimetre grid) and
// scores as the plan does. Challenge2's odd widths (43 mm) put centres on half millimetres,
// which whole-millimetre PlacePositions round: at most half a millimetre, one read tick.
TEST(VmacPackList, RoundTripOfAPlan) {
  const Order order = ParseVmacOrder(ReadData("Challenge2.order.xml"));
  Params params;
  params.max_candidates = 1;
  Result<Solution> plan = Optimize(order.instance, params);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  ASSERT_GE(plan->bins.size(), 1u);
  const std::string xml = VmacPackList(order, *plan);
  EXPECT_NE(xml.find("<Barcode>000183774001</Barcode>"), std::string::npos);
  EXPECT_NE(xml.find("<Description>083774_1128_12OZ CN 12/2 FM</Description>"), std::string::npos);

  ValidationErrors errors;
  std::optional<VmacPackListRead> read = ReadVmacPackList(order, xml, &errors);
  ASSERT_TRUE(read) << errors.Summary();
  ASSERT_EQ(read->pallets.size(), plan->bins.size());
  EXPECT_DOUBLE_EQ(read->order.ticks_per_unit, 2 * order.ticks_per_unit);
  std::int64_t read_units = 0;
  for (std::size_t b = 0; b < plan->bins.size(); ++b) {
    EXPECT_EQ(read->unknown[b], 0);
    std::vector<Placement> planned = plan->bins[b].placements;
    std::sort(planned.begin(), planned.end(),
              [](const Placement& x, const Placement& y) { return x.sequence < y.sequence; });
    const std::vector<Placement>& back = read->pallets[b].placements;
    ASSERT_EQ(back.size(), planned.size());
    read_units += static_cast<std::int64_t>(back.size());
    for (std::size_t k = 0; k < back.size(); ++k) {
      EXPECT_EQ(back[k].sequence, static_cast<int>(k));
      EXPECT_EQ(back[k].item, planned[k].item);
      for (int a = 0; a < 3; ++a) {
        EXPECT_LE(std::abs(back[k].position[a] - 2 * planned[k].position[a]), a < 2 ? 1 : 0)
            << "pallet " << b << " box " << k;
        EXPECT_EQ(back[k].size[a], 2 * planned[k].size[a]);
      }
    }
  }
  EXPECT_EQ(read_units, order.instance.total_units());
}

// Even sizes: every centre is a whole millimetre and the round trip is exact, score included.
TEST(VmacPackList, RoundTripIsExactForEvenSizes) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(
      R"({"bin":{"size":[1200,800,1000]},"items":[
          {"sku":"A","size":[400,300,200],"quantity":7,"weight":3,"rotation":"upright"},
          {"sku":"B","size":[250,200,150],"quantity":9,"weight":1,"rotation":"upright"}]})",
      &errors);
  ASSERT_TRUE(order) << errors.Summary();
  Params params;
  params.max_candidates = 1;
  Result<Solution> plan = Optimize(order->instance, params);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  std::optional<VmacPackListRead> read =
      ReadVmacPackList(*order, VmacPackList(*order, *plan), &errors);
  ASSERT_TRUE(read) << errors.Summary();
  ASSERT_EQ(read->pallets.size(), plan->bins.size());
  for (std::size_t b = 0; b < plan->bins.size(); ++b) {
    std::vector<Placement> planned = plan->bins[b].placements;
    std::sort(planned.begin(), planned.end(),
              [](const Placement& x, const Placement& y) { return x.sequence < y.sequence; });
    const std::vector<Placement>& back = read->pallets[b].placements;
    ASSERT_EQ(back.size(), planned.size());
    for (std::size_t k = 0; k < back.size(); ++k) {
      for (int a = 0; a < 3; ++a) EXPECT_EQ(back[k].position[a], 2 * planned[k].position[a]);
    }
    const PalletScore direct = ScorePallet(order->instance, plan->bins[b], 0);
    const PalletScore again = ScorePallet(read->order.instance, read->pallets[b], 0);
    EXPECT_NEAR(direct.score, again.score, 1e-9);
    EXPECT_EQ(again.errors, direct.errors);
  }
}

// A 43-mm-wide box flush with either edge stays on the deck once its centre is rounded.
TEST(VmacPackList, HalfMillimetreCentresRoundTowardThePalletCentre) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(
      R"({"bin":{"size":[406,305,406]},"items":[{"sku":"A","size":[43,132,41],"quantity":2}]})",
      &errors);
  ASSERT_TRUE(order) << errors.Summary();
  Solution plan;
  plan.bins.push_back({});
  plan.bins[0].placements = {
      {.item = 0, .unit = 0, .position = {0, 0, 0}, .size = {43, 132, 41}},
      {.item = 0, .unit = 1, .position = {363, 0, 0}, .size = {43, 132, 41}, .sequence = 1}};
  const std::string xml = VmacPackList(*order, plan);
  EXPECT_NE(xml.find("<X>22</X>"), std::string::npos) << xml;   // 21.5 -> 22
  EXPECT_NE(xml.find("<X>384</X>"), std::string::npos) << xml;  // 384.5 -> 384
}

// Odd widths side by side: each moves the least that keeps it clear of the one before, so the
// written pack list has no intersection; a box between two that cannot move is reported.
TEST(VmacPackList, HalfMillimetreShiftsKeepNeighboursApart) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(
      R"({"bin":{"size":[406,305,406]},"items":[{"sku":"A","size":[43,132,41],"quantity":3},
          {"sku":"B","size":[100,132,41],"quantity":2}]})",
      &errors);
  ASSERT_TRUE(order) << errors.Summary();
  auto pack = [&](std::vector<Placement> placements) {
    Solution plan;
    plan.bins.push_back({});
    for (std::size_t k = 0; k < placements.size(); ++k) {
      placements[k].unit = static_cast<int>(k);
      placements[k].sequence = static_cast<int>(k);
    }
    plan.bins[0].placements = std::move(placements);
    const std::string xml = VmacPackList(*order, plan);
    std::optional<VmacPackListRead> read = ReadVmacPackList(*order, xml, &errors);
    EXPECT_TRUE(read) << errors.Summary();
    return std::make_pair(xml, ScorePallet(read->order.instance, read->pallets[0], 0));
  };
  // B [0, 100), A [100, 143), A [143, 186): the first A cannot move down (B), so both move up.
  auto [chain, chain_score] = pack({{.item = 1, .position = {0, 0, 0}, .size = {100, 132, 41}},
                                    {.item = 0, .position = {100, 0, 0}, .size = {43, 132, 41}},
                                    {.item = 0, .position = {143, 0, 0}, .size = {43, 132, 41}}});
  EXPECT_EQ(chain_score.errors, 0) << chain;
  EXPECT_EQ(chain.find("<!--"), std::string::npos);
  // B, A, B all touching: A has no way to go.
  auto [squeezed, squeezed_score] =
      pack({{.item = 1, .position = {0, 0, 0}, .size = {100, 132, 41}},
            {.item = 0, .position = {100, 0, 0}, .size = {43, 132, 41}},
            {.item = 1, .position = {143, 0, 0}, .size = {100, 132, 41}}});
  EXPECT_EQ(squeezed_score.errors, 1);
  EXPECT_NE(squeezed.find("press 1 pairs of boxes"), std::string::npos) << squeezed;
}

TEST(VmacPackList, WritesCodesCentresAndGeneratedBarcodes) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(
      R"({"order_id":"PO-9","bin":{"size":[1200,800,1000]},
          "items":[{"sku":"A","size":[400,300,200],"quantity":2,"weight":2,"rotation":"upright"}]})",
      &errors);
  ASSERT_TRUE(order) << errors.Summary();
  Solution plan;
  PackedBin bin;
  Placement first{.item = 0, .unit = 0, .position = {0, 0, 0}, .size = {400, 300, 200}};
  Placement second{
      .item = 0, .unit = 1, .position = {400, 0, 0}, .size = {300, 400, 200}, .sequence = 1};
  bin.placements = {second, first};  // written in sequence order whatever the list's
  plan.bins = {bin};
  std::string xml = VmacPackList(*order, plan);
  std::erase_if(xml, [](char c) { return c == ' ' || c == '\n'; });  // the indentation
  auto at = [&](const std::string& s) { return xml.find(s); };
  EXPECT_NE(at("<OrderID>PO-9</OrderID>"), std::string::npos);
  EXPECT_NE(at("<Barcode>A-1</Barcode>"), std::string::npos);
  EXPECT_NE(at("<Barcode>A-2</Barcode>"), std::string::npos);
  EXPECT_LT(at("<Barcode>A-1</Barcode>"), at("<Barcode>A-2</Barcode>"));
  EXPECT_NE(at("<PlacePosition><X>200</X><Y>150</Y><Z>200</Z>"), std::string::npos) << xml;
  EXPECT_NE(at("<X>550</X>"), std::string::npos);
  EXPECT_NE(at("<Orientation>2</Orientation>"), std::string::npos);
  EXPECT_NE(at("<PackSequence>2</PackSequence>"), std::string::npos);
  EXPECT_NE(at("<Weight>2000</Weight>"), std::string::npos);

  // An order built without the sizes as given, articles or barcodes writes the same list.
  Order bare = *order;
  bare.item_sizes.clear();
  bare.item_articles.clear();
  bare.item_barcodes.clear();
  std::string again = VmacPackList(bare, plan);
  std::erase_if(again, [](char c) { return c == ' ' || c == '\n'; });
  EXPECT_EQ(again, xml);
}

TEST(ReadVmacPackList, UnknownArticlesAreCountedBadPackagesNamed) {
  const Order order = ParseVmacOrder(ReadData("Challenge2.order.xml"));
  const std::string pallet_head =
      "<Response><PackList><OrderID>1</OrderID><PackPallets><PackPallet>"
      "<PalletNumber>1</PalletNumber><Packages>";
  const std::string tail = "</Packages></PackPallet></PackPallets></PackList></Response>";
  auto package = [](const std::string& id, const std::string& orientation, const std::string& x) {
    return "<Package><PackSequence>1</PackSequence><Article><ID>" + id +
           "</ID></Article><PlacePosition><X>" + x +
           "</X><Y>66</Y><Z>41</Z></PlacePosition>"
           "<Orientation>" +
           orientation + "</Orientation></Package>";
  };
  ValidationErrors errors;
  std::optional<VmacPackListRead> read = ReadVmacPackList(
      order, pallet_head + package("83777", "2", "22") + package("999", "1", "70") + tail, &errors);
  ASSERT_TRUE(read) << errors.Summary();
  ASSERT_EQ(read->pallets.size(), 1u);
  EXPECT_EQ(read->pallets[0].placements.size(), 1u);
  EXPECT_EQ(read->unknown[0], 1);
  const Placement& p = read->pallets[0].placements[0];
  EXPECT_EQ(p.position, (Point{1, 0, 0}));  // half millimetres: x 22 - 43 / 2 = 0.5 mm
  EXPECT_EQ(p.size, (Dims{86, 264, 82}));

  const std::optional<VmacPackListRead> bad = ReadVmacPackList(
      order, pallet_head + package("83777", "2", "22") + package("83777", "30", "2x") + tail,
      &errors);
  EXPECT_FALSE(bad);
  EXPECT_FALSE(errors.syntax);
  const std::string second = "/Response/PackList/PackPallets/PackPallet[1]/Packages/Package[2]";
  EXPECT_TRUE(HasError(errors, second + "/Orientation", "must be an integer in 1..24"));
  EXPECT_TRUE(HasError(errors, second + "/PlacePosition/X", "must be a number"));

  EXPECT_FALSE(ReadVmacPackList(order, "<Response><PackList>", &errors));
  EXPECT_TRUE(errors.syntax);
  EXPECT_FALSE(ReadVmacPackList(order, "<Response/>", &errors));
  EXPECT_TRUE(HasError(errors, "/Response/PackList", "is required"));
}

// The competition's reference (../shared/data/vmac/README.md): Challenge2.packlist.xml against
// Challenge2.order.xml with Config1 scores 90.378330, every term as listed there.
TEST(ReferenceScore, Challenge2PackListReproducesTheCompetitionsScorer) {
  const Order order = ParseVmacOrder(ReadData("Challenge2.order.xml"));
  ValidationErrors errors;
  std::optional<VmacPackListRead> read =
      ReadVmacPackList(order, ReadData("Challenge2.packlist.xml"), &errors);
  ASSERT_TRUE(read) << errors.Summary();
  ASSERT_EQ(read->pallets.size(), 1u);
  const double tpm = TicksPerMm(read->order);
  EXPECT_DOUBLE_EQ(tpm, 2);
  ScoreConfig config;
  config.overhang.taper = 10 * tpm;
  const std::int64_t placed = static_cast<std::int64_t>(read->pallets[0].placements.size());
  const PalletScore s =
      ScorePackList(read->order.instance, read->pallets[0], order.instance.total_units() - placed,
                    read->unknown[0], config);
  EXPECT_NEAR(s.score, 90.378330, 5e-7);
  EXPECT_EQ(s.errors, 0);
  EXPECT_EQ(s.missing, 0);
  EXPECT_EQ(s.boxes, 124);
  EXPECT_DOUBLE_EQ(s.right_stuff, 1);
  EXPECT_DOUBLE_EQ(s.overhang_raw, 0);
  EXPECT_DOUBLE_EQ(s.overhang, 1);
  EXPECT_NEAR(s.volume_density, 0.7615279012, 1e-10);
  EXPECT_NEAR(s.overlap_fraction, 0.8489313265, 1e-10);
  EXPECT_NEAR(s.connections_below_raw, 2.677419355, 1e-9);
  EXPECT_NEAR(s.connections_below, 0.8924731183, 1e-10);
  EXPECT_NEAR(s.cog_inverse_relative_height, 0.919767465, 1e-9);
  EXPECT_NEAR(s.cog_relative_offset_raw, 0.988320356, 1e-9);
  EXPECT_DOUBLE_EQ(s.cog_relative_offset, 1);
  EXPECT_NEAR(s.height / tpm / 1000, 0.369, 1e-12);
  EXPECT_NEAR(s.weight, 62, 1e-9);
  EXPECT_NEAR(s.cog[2] / tpm / 1000, 0.152758, 5e-7);
  EXPECT_NEAR(s.cog_offset[0], 0.0116796, 5e-8);
  EXPECT_NEAR(s.cog_offset[1], 0.00936013, 5e-9);
}

}  // namespace
}  // namespace jp::api
