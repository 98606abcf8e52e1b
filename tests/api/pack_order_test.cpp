// PackOrder, the use case shared by `jampacker pack` and the workers: parse, plan, check, write.
#include "api/pack_order.h"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/cell_reach.h"
#include "executor/cell/reference_cells.h"

namespace jp::api {
namespace {

std::string SmallOrder() {
  return R"({"order_id":"PO-7","bin":{"size":[100,100,100]},"items":[
    {"sku":"A","size":[50,50,50],"quantity":6},{"sku":"B","size":[100,100,50],"quantity":1}]})";
}

// The paper's Table II: three boxes Jampack puts in one bin and EP-FFD needs two for.
std::string TableTwo() {
  return R"({"units":"cm","bin":{"size":[10,10,10]},"items":[
    {"sku":"red","size":[4,4,8],"rotation":"none"},{"sku":"blue","size":[8,4,4],"rotation":"none"},
    {"sku":"third","size":[4,8,4],"rotation":"none"}],
    "options":{"min_support":0,"keep_order":true}})";
}

TEST(PackOrderTest, WritesACompactPlanOfEveryUnit) {
  Result<std::string> plan = PackOrder(SmallOrder(), {});
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  EXPECT_EQ(plan->find('\n'), std::string::npos);
  nlohmann::json doc = nlohmann::json::parse(*plan);
  EXPECT_EQ(doc["order_id"], "PO-7");
  EXPECT_EQ(doc["planner"], "jampack");
  EXPECT_EQ(doc["stats"]["placed"], 7);
}

TEST(PackOrderTest, PrettyEndsWithANewline) {
  PackOptions options;
  options.pretty = true;
  Result<std::string> plan = PackOrder(SmallOrder(), options);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  ASSERT_FALSE(plan->empty());
  EXPECT_EQ(plan->back(), '\n');
  EXPECT_EQ(nlohmann::json::parse(*plan)["stats"]["placed"], 7);
}

TEST(PackOrderTest, PlannerOptionOverridesTheOrder) {
  PackOptions options;
  options.planner = Planner::kEpFfd;
  Result<std::string> plan = PackOrder(TableTwo(), options);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  nlohmann::json doc = nlohmann::json::parse(*plan);
  EXPECT_EQ(doc["planner"], "ep-ffd");
  EXPECT_EQ(doc["stats"]["bins"], 2);
  Result<std::string> jampack = PackOrder(TableTwo(), {});
  ASSERT_TRUE(jampack.ok()) << jampack.status().ToString();
  EXPECT_EQ(nlohmann::json::parse(*jampack)["stats"]["bins"], 1);
}

TEST(PackOrderTest, InvalidOrderHandsBackTheFieldErrors) {
  ValidationErrors errors;
  Result<std::string> r = PackOrder(
      R"({"bin":{"size":[100,100,100]},"items":[{"sku":"A","size":[0,1,1]}]})", {}, &errors);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message().rfind("invalid order: ", 0), 0u) << r.status().message();
  ASSERT_FALSE(errors.errors.empty());
  EXPECT_EQ(errors.errors[0].pointer.rfind("/items/0/size", 0), 0u) << errors.errors[0].pointer;
  EXPECT_FALSE(errors.syntax);

  ValidationErrors syntax;
  EXPECT_EQ(PackOrder("not json", {}, &syntax).status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(syntax.syntax);
  EXPECT_EQ(PackOrder("not json", {}).status().code(), StatusCode::kInvalidArgument);
}

TEST(PackOrderTest, LimitsApply) {
  PackOptions options;
  options.limits.max_units = 3;
  ValidationErrors errors;
  Result<std::string> r = PackOrder(SmallOrder(), options, &errors);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().ToString();
  EXPECT_FALSE(errors.errors.empty());
}

TEST(PackOrderTest, ProgressSeesEveryUnitAndCanCancel) {
  std::int64_t last_placed = -1, last_total = -1;
  PackOptions options;
  options.progress = [&](std::int64_t placed, std::int64_t total) {
    last_placed = placed;
    last_total = total;
    return true;
  };
  ASSERT_TRUE(PackOrder(SmallOrder(), options).ok());
  EXPECT_EQ(last_placed, 7);
  EXPECT_EQ(last_total, 7);

  options.progress = [](std::int64_t, std::int64_t) { return false; };
  Result<std::string> r = PackOrder(SmallOrder(), options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(r.status().message(), "canceled");
}

// Jampack and EP-FFD keep packing inside the footprint: on a pallet with overhang their plans
// (checked by PackOrder, support over the deck) place every unit exactly as in the plain bin.
TEST(PackOrderTest, JampackAndEpFfdPlacePalletsInsideTheFootprint) {
  for (const char* planner : {"jampack", "ep-ffd"}) {
    const std::string items = R"("items":[{"sku":"A","size":[400,300,250],"quantity":9,"weight":8,
        "rotation":"upright"},{"sku":"B","size":[600,400,200],"quantity":3,"weight":12}],
        "options":{"stability":"equilibrium"}})";
    const std::string head =
        std::string(R"({"planner":")") + planner + R"(","bin":{"size":[1200,800,900])";
    Result<std::string> plain = PackOrder(head + "}," + items, {});
    Result<std::string> pallet = PackOrder(head + R"(,"overhang":[50,30]},)" + items, {});
    ASSERT_TRUE(plain.ok()) << plain.status().ToString();
    ASSERT_TRUE(pallet.ok()) << pallet.status().ToString();
    const nlohmann::json a = nlohmann::json::parse(*plain), b = nlohmann::json::parse(*pallet);
    ASSERT_EQ(a["bins"].size(), b["bins"].size()) << planner;
    for (std::size_t k = 0; k < a["bins"].size(); ++k) {
      EXPECT_EQ(a["bins"][k]["placements"], b["bins"][k]["placements"]) << planner;
      for (const nlohmann::json& p : b["bins"][k]["placements"]) {
        EXPECT_GE(p["position"][0].get<double>(), 0) << planner;
        EXPECT_GE(p["position"][1].get<double>(), 0) << planner;
      }
    }
  }
}

TEST(PackOrderTest, SimulateAddsThePhysicsVerdict) {
  Result<std::string> plain = PackOrder(SmallOrder(), {});
  ASSERT_TRUE(plain.ok()) << plain.status().ToString();
  EXPECT_FALSE(nlohmann::json::parse(*plain).contains("simulation"));

  PackOptions options;
  options.simulate = true;
  Result<std::string> plan = PackOrder(SmallOrder(), options);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  nlohmann::json doc = nlohmann::json::parse(*plan);
  ASSERT_TRUE(doc.contains("simulation"));
  const nlohmann::json& simulation = doc["simulation"];
  EXPECT_EQ(simulation["settings"]["shake_g"], 0.2);  // the order's default shake_g
  ASSERT_EQ(simulation["bins"].size(), doc["bins"].size());
  std::size_t units = 0;
  for (const auto& bin : simulation["bins"]) units += bin["units"].size();
  EXPECT_EQ(units, 7u);
  // Jampack's plan of full-support cubes in a cube stays put without a shake.
  EXPECT_EQ(simulation["moved_settle"], 0);
  EXPECT_TRUE(simulation["moved_shake"].is_number());
}

}  // namespace
}  // namespace jp::api

namespace jp::api {
namespace {

// Issue 10: shaped items pack (heightmap, the default for them) into a plan that passes the
// checker PackOrder runs on its own text; a planner forced by the caller is refused by name.
TEST(PackOrderTest, ShapedItemsPackWithTheHeightmapAndOtherPlannersAreRefused) {
  const std::string order = R"({"bin":{"size":[300,200,150]},"items":[
    {"sku":"can","quantity":4,"shape":{"primitive":"cylinder","radius":30,"height":90}},
    {"sku":"ell","quantity":2,"shape":{"primitive":"l-block","size":[80,40,60],"thickness":20}},
    {"sku":"box","size":[60,40,30]}],"options":{"stability":"com"}})";
  Result<std::string> plan = PackOrder(order, {});
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  nlohmann::json doc = nlohmann::json::parse(*plan);
  EXPECT_EQ(doc["planner"], "heightmap");
  EXPECT_EQ(doc["stats"]["placed"], 7);
  PackOptions jampack;
  jampack.planner = Planner::kJampack;
  Result<std::string> refused = PackOrder(order, jampack);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("heightmap"), std::string::npos);
}

// options.cell: a deliberately huge bin (6 x 6 m) in the reference cell's bin frame. Without the
// cell Jampack fills the floor from the far corner outwards, beyond the arm's reach; with it
// every placement is one the arm reaches (the candidates beyond reach were skipped for others),
// every unit is still placed, and the plan passes the checker (PackOrder verifies it).
std::string HugeBinOrder(const std::string& options) {
  return R"({"bin":{"size":[6000,6000,1000]},"items":[
    {"sku":"A","size":[400,400,200],"quantity":120,"rotation":"none"}],
    "options":{"min_support":0)" +
         options + "}}";
}

TEST(PackOrderTest, AReferenceCellKeepsPlacementsWithinTheArmsReach) {
  for (const std::string cell : {"kr120r2500pro", "kr150r3100-2"}) {
    const exec::Cell model = *exec::ReferenceCell(cell);
    int unreachable_without = 0;
    for (const bool with_cell : {false, true}) {
      const std::string order_text =
          HugeBinOrder(with_cell ? R"(,"cell":")" + cell + "\"" : std::string());
      std::optional<Order> order = ParseOrder(order_text, nullptr);
      ASSERT_TRUE(order);
      EXPECT_EQ(order->cell, with_cell ? cell : "");
      Result<std::string> plan = PackOrder(order_text, {});
      ASSERT_TRUE(plan.ok()) << plan.status().ToString();
      const nlohmann::json doc = nlohmann::json::parse(*plan);
      EXPECT_EQ(doc["stats"]["placed"], 120);
      const double ticks = order->ticks_per_unit;
      int unreachable = 0;
      for (const auto& bin : doc["bins"]) {
        for (const auto& p : bin["placements"]) {
          const Point at{static_cast<Length>(p["position"][0].get<double>() * ticks),
                         static_cast<Length>(p["position"][1].get<double>() * ticks),
                         static_cast<Length>(p["position"][2].get<double>() * ticks)};
          const Dims size{static_cast<Length>(p["size"][0].get<double>() * ticks),
                          static_cast<Length>(p["size"][1].get<double>() * ticks),
                          static_cast<Length>(p["size"][2].get<double>() * ticks)};
          if (!CellReaches(model, 0.001 / ticks, order->instance.bin().size, BoxAt(at, size))) {
            ++unreachable;
          }
        }
      }
      if (with_cell) {
        EXPECT_EQ(unreachable, 0) << cell;
      } else {
        unreachable_without = unreachable;
      }
    }
    EXPECT_GT(unreachable_without, 0) << cell << ": the bin must reach beyond the arm";
  }
}

// options.cell naming a stored cell: refused unless the caller resolved it; resolved, it plans
// as the reference cell it copies.
TEST(PackOrderTest, AStoredCellIdPlansWithTheResolvedCell) {
  const std::string id = "c0123456789abcdef0123456789abcdef";
  auto order_naming = [](const std::string& cell) {
    return R"({"bin":{"size":[1200,800,1000]},"items":[
      {"sku":"A","size":[400,300,200],"quantity":6}],"options":{"cell":")" +
           cell + "\"}}";
  };
  const std::string order_text = order_naming(id);
  Result<std::string> unresolved = PackOrder(order_text, {});
  ASSERT_FALSE(unresolved.ok());
  EXPECT_EQ(unresolved.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(unresolved.status().message().find("/options/cell"), std::string::npos);
  PackOptions resolved;
  resolved.stored_cell = exec::ReferenceCell("kr120r2500pro");
  Result<std::string> stored = PackOrder(order_text, resolved);
  ASSERT_TRUE(stored.ok()) << stored.status().ToString();
  Result<std::string> reference = PackOrder(order_naming("kr120r2500pro"), {});
  ASSERT_TRUE(reference.ok());
  EXPECT_EQ(nlohmann::json::parse(*stored)["bins"], nlohmann::json::parse(*reference)["bins"]);
}

// A unit whose top is out of reach in every spot of an empty bin is unpacked, and says why.
TEST(PackOrderTest, UnitsOutOfTheCellsReachAreUnpackedWithTheReason) {
  Result<std::string> plan = PackOrder(
      R"({"bin":{"size":[1200,800,4000]},"items":[
        {"sku":"tall","size":[400,300,3500],"rotation":"none"},
        {"sku":"low","size":[400,300,200],"quantity":2}],
        "options":{"cell":"kr120r2500pro"}})",
      {});
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  const nlohmann::json doc = nlohmann::json::parse(*plan);
  EXPECT_EQ(doc["stats"]["placed"], 2);
  ASSERT_EQ(doc["unpacked"].size(), 1u);
  EXPECT_EQ(doc["unpacked"][0]["sku"], "tall");
  EXPECT_EQ(doc["unpacked"][0]["reason"].get<std::string>().rfind(
                "out of reach of cell kr120r2500pro", 0),
            0u)
      << doc["unpacked"][0]["reason"];
}

// A planner that does not consult the reach refuses the order at /options/cell.
TEST(PackOrderTest, PlannersThatDoNotConsultTheCellRefuseIt) {
  ValidationErrors errors;
  Result<std::string> r = PackOrder(
      R"({"planner":"heightmap","bin":{"size":[1200,800,1000]},
          "items":[{"sku":"A","size":[400,300,200]}],"options":{"cell":"kr120r2500pro"}})",
      {}, &errors);
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(errors.errors.size(), 1u);
  EXPECT_EQ(errors.errors[0].pointer, "/options/cell");
  EXPECT_NE(errors.errors[0].message.find("heightmap"), std::string::npos);
}

}  // namespace
}  // namespace jp::api
