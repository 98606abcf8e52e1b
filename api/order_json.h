// Order JSON -> validated model, and plan model <-> plan JSON. The only place that knows the
// JSON contract (README "JSON contract"); validation errors name fields by JSON pointer.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/model/instance.h"
#include "core/model/solution.h"
#include "core/optimize.h"

namespace jp::api {

struct FieldError {
  std::string pointer;  // RFC 6901, e.g. "/items/3/size/0"; "" for the whole document
  std::string message;  // e.g. "must be > 0"
};

struct ValidationErrors {
  bool syntax = false;  // true: not JSON at all (HTTP 400); false: invalid order (422)
  std::vector<FieldError> errors;
  std::string Summary() const;  // "pointer: message; pointer: message"
};

// options.voxel_mm: the voxel edge of items[].shape (thesis 002, §3-1-4: 0.67 cm).
inline constexpr double kDefaultVoxelMm = 6.7;
inline constexpr double kMinVoxelMm = 1;
inline constexpr double kMaxVoxelMm = 50;

// Documented limits (README "Limits", openapi.yaml).
struct OrderLimits {
  std::int64_t max_units = kMaxUnits;    // sum of quantities
  std::int64_t max_item_types = 10'000;  // policy; the core allows kMaxItemTypes
  double max_extent = 1e6;               // any size component, in the order's units
  // Strings (UTF-8 bytes, no control characters). A plan repeats the sku once per unit, so its
  // limit is what bounds a plan's size by a constant per unit (README "Limits").
  std::size_t max_sku_bytes = 128;
  std::size_t max_order_id_bytes = 256;
  // items[].article (id, type, family: max_sku_bytes; description: this) and items[].barcodes
  // (each max_sku_bytes, as many as the line's quantity): the VMAC fields a pack list repeats.
  std::size_t max_description_bytes = 256;
  // VMAC XML documents (api/vmac_xml.h): the text's size, like an HTTP request body; the nesting
  // is max_depth, the counts are max_item_types (order lines) and max_units (barcodes, packages).
  std::size_t max_xml_bytes = 8u << 20;
  std::int64_t max_simulated_units = 5000;  // options.simulate (sim::kMaxBodies per bin)
  // items[].shape: inside tests the order's voxel models may take, estimated from each hull's
  // diagonal (a mesh's test walks an AABB tree: about 1 us; a primitive's about 10 ns).
  double max_mesh_voxel_tests = 1 << 23;
  double max_voxel_tests = 1 << 27;
  int max_depth = 32;    // JSON nesting
  int max_errors = 100;  // reported; the rest are counted in one last entry
};

// The VMAC article of an item line (its order.xml Article, kept so a pack list can repeat it).
struct ItemArticle {
  std::string id, description, type, family;
};

// A validated order: the core instance plus what is needed to write sizes back in user units.
struct Order {
  std::string order_id;
  // Where the service POSTs the finished job (api/callback_url.h checked its syntax); empty:
  // nowhere. Not the planner's business: it never reaches the core.
  std::string callback_url;
  std::string units = "mm";
  Planner planner = Planner::kJampack;
  Instance instance;
  double ticks_per_unit = 1;                      // positions = ticks / ticks_per_unit
  std::array<double, 3> bin_size{};               // as given
  std::array<double, 2> bin_overhang{};           // as given, per side (x, y); 0: none
  std::vector<std::array<double, 3>> item_sizes;  // as given, per item type
  // Per item type: items[].article and items[].barcodes (empty when not given; else one per
  // unit, unit u's barcode at index u).
  std::vector<std::optional<ItemArticle>> item_articles;
  std::vector<std::vector<std::string>> item_barcodes;
  bool simulate = false;           // options.simulate
  double shake_g = 0.2;            // options.shake_g
  LayeredParams layered;           // options.layered (tolerance in ticks)
  HeightmapParams heightmap;       // options.heightmap (resolution in ticks)
  QuasiOnlineParams quasi_online;  // options.quasi_online
  double voxel_mm = 6.7;           // options.voxel_mm (items[].shape), as given
  // options.cell: a reference cell's name (executor/cell/reference_cells.h) or a stored cell's
  // id (IsStoredCellId; the caller resolves it, PackOptions::stored_cell) whose reach filters
  // candidate positions (api/cell_reach.h); empty: none.
  std::string cell;
  Objective objective = Objective::kMinBins;  // options.objective
  // options.quality (unset: the caller's default, api::PackOptions::quality) and
  // options.time_budget_ms (zero: none), Jampack's improvement search (core/optimize.h).
  std::optional<Quality> quality;
  std::chrono::milliseconds search_time{0};
};

// options.quality's names, in the order of jp::Quality.
inline constexpr std::string_view kQualityNames[] = {"fast", "balanced", "best"};
// The form of a stored cell's id ("c" + 32 lower-case hex digits, service/store/cell_store.h).
bool IsStoredCellId(std::string_view id);

// options.layered.variants: the names of the layered planner's variant families.
struct LayeredFamilyName {
  std::string_view name;
  LayeredVariantFamily family;
};
inline constexpr LayeredFamilyName kLayeredFamilyNames[] = {
    {"sort-area", kLayeredSortArea},       {"sort-longest-side", kLayeredSortLongest},
    {"sort-weight", kLayeredSortWeight},   {"turn-articles", kLayeredRotateArticles},
    {"turn-pallet", kLayeredRotatePallet}, {"split-pallet", kLayeredSplitPallet},
    {"jampack-rest", kLayeredJampackRest}, {"heavy-centre", kLayeredHeavyCentre},
    {"unspread", kLayeredUnspread},        {"cross-layers", kLayeredCrossLayers},
    {"centre-rest", kLayeredCentreRest},   {"use-overhang", kLayeredUseOverhang},
};

// Ticks per millimetre: com_margin is in mm whatever the order's `units`.
double TicksPerMm(const Order& order);
// Stability bounds of the contract (README "Limits"); the core's own are in instance.h.
inline constexpr double kMaxComMarginMm = 1000;
inline constexpr double kMaxShakeG = 1.0;

// Validates the whole order and reports every problem found (errors is reset first). Item lines
// may share a sku only if their sizes differ (as boxes, in any orientation): a plan names an item
// by sku and placed size, so two lines with the same sku and size could not be told apart.
std::optional<Order> ParseOrder(std::string_view json_text, ValidationErrors* errors,
                                const OrderLimits& limits = {});
std::optional<Order> ParseOrder(const nlohmann::json& document, ValidationErrors* errors,
                                const OrderLimits& limits = {});
// Text overloads for the argument types that would otherwise be ambiguous (nlohmann::json is
// implicitly constructible from strings): all of them parse text.
inline std::optional<Order> ParseOrder(const std::string& json_text, ValidationErrors* errors,
                                       const OrderLimits& limits = {}) {
  return ParseOrder(std::string_view(json_text), errors, limits);
}
inline std::optional<Order> ParseOrder(const char* json_text, ValidationErrors* errors,
                                       const OrderLimits& limits = {}) {
  return ParseOrder(std::string_view(json_text), errors, limits);
}

// Names from the core's planner registry (core/planners/registry.h).
const char* PlannerName(Planner p);  // "jampack", "ep-ffd", "auto"
std::optional<Planner> ParsePlanner(std::string_view name);

// The JSON pointer of the order field the core's InstanceBuilder rejected ("" for none).
std::string PointerOf(const InstanceField& field);

// The plan document of the README's contract, keys in the README's order. Every size and
// position is the one the planner used, on the tick grid (items rounded up, the bin down), so
// the plan is consistent in its own numbers. Beyond the README's example, each `unpacked`
// entry also carries the item line's `size`, which tells apart lines that share a sku.
nlohmann::ordered_json PlanToJson(const Order& order, const Solution& solution, Planner planner,
                                  double elapsed_ms);
// The precision of a plan's stability figures (PlanToJson rounds them to these steps; VerifyPlan
// allows for it when comparing them with the checker's).
inline constexpr double kPlanComMarginStepMm = 0.01;  // placement com_margin
inline constexpr double kPlanLoadStepKg = 0.001;      // placement load
inline constexpr double kPlanCogStepTicks = 1;        // bin cog: on the tick grid, like positions

// Reads a plan document back (for `jampacker check`); positions must lie on the order's tick grid.
// A placement's item is the line with its sku whose size on the grid (or, as in plans written
// before sizes were reported on the grid, as given), in some orientation, equals the
// placement's size (the only line with that sku if none does, so the checker can report the
// wrong size). Unpacked entries carry `size` for the same purpose when a sku has several lines.
// Only structure is checked here (fields, types, grid, names); overlap, support, counts and the
// like are left to CheckPlan. The stability figures a plan declares (`load`, `com_margin`, bin
// `cog`) are read into the Solution for CheckPlan to compare with its own; a figure the plan
// does not state (plans written before issue 8) or states as null reads as NaN: "not declared",
// which CheckPlan does not compare.
std::optional<Solution> ParsePlan(const Order& order, const nlohmann::json& plan,
                                  ValidationErrors* errors);

}  // namespace jp::api
