#include "api/order_json.h"

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "api/json_fields.h"
#include "api/json_text.h"
#include "api/tick_grid.h"
#include "core/planners/registry.h"

namespace jp::api {

using nlohmann::json;

std::string ValidationErrors::Summary() const {
  std::string out;
  for (const FieldError& e : errors) {
    if (!out.empty()) out += "; ";
    out += e.pointer.empty() ? e.message : e.pointer + ": " + e.message;
  }
  return out;
}

const char* PlannerName(Planner p) { return EntryOf(p).name.data(); }

std::optional<Planner> ParsePlanner(std::string_view name) {
  if (const PlannerEntry* e = FindPlanner(name)) return e->planner;
  return std::nullopt;
}

namespace {

// An item line as read, before the tick grid is known.
struct ItemLine {
  ItemType item;
  std::array<double, 3> size{};
  bool valid = true;
};

Rotation RotationFromName(const std::string& name) {
  if (name == "upright") return Rotation::kUpright;
  if (name == "none") return Rotation::kNone;
  return Rotation::kAny;
}

// A size: 3 finite numbers in (0, max_extent].
std::optional<std::array<double, 3>> ReadSize(FieldReader& r, const json& v, const std::string& at,
                                              const OrderLimits& limits) {
  std::optional<std::array<double, 3>> size = r.Triple(v, at);
  if (!size) return std::nullopt;
  bool ok = true;
  for (int a = 0; a < 3; ++a) {
    const std::string component = at + "/" + std::to_string(a);
    if (!((*size)[a] > 0)) {
      r.Fail(component, "must be > 0");
      ok = false;
    } else if ((*size)[a] > limits.max_extent) {
      r.Fail(component, "must be <= " + FormatNumber(limits.max_extent));
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return size;
}

std::optional<double> ReadWeight(FieldReader& r, const json& v, const std::string& at) {
  return r.NumberIn(v, at, 0, std::numeric_limits<double>::max(), "must be a number >= 0");
}

void ReadHeader(FieldReader& r, const json& doc, const OrderLimits& limits, Order& order) {
  if (const json* v = r.Member(doc, "order_id", "/order_id", false)) {
    if (auto s = r.Text(*v, "/order_id", limits.max_order_id_bytes, false)) order.order_id = *s;
  }
  if (const json* v = r.Member(doc, "units", "/units", false)) {
    if (auto s = r.OneOf(*v, "/units", {"mm", "cm", "m", "in"})) order.units = *s;
  }
  if (const json* v = r.Member(doc, "planner", "/planner", false)) {
    // The registry's names (FieldReader::OneOf's wording, which takes a fixed list).
    const PlannerEntry* entry =
        v->is_string() ? FindPlanner(v->get_ref<const std::string&>()) : nullptr;
    if (entry) {
      order.planner = entry->planner;
    } else {
      r.Fail("/planner", "must be one of " + PlannerNames());
    }
  }
}

std::optional<BinType> ReadBin(FieldReader& r, const json& doc, const OrderLimits& limits,
                               std::array<double, 3>& given) {
  const json* bin = r.Member(doc, "bin", "/bin", true);
  if (!bin || !r.Object(*bin, "/bin")) return std::nullopt;
  BinType out;
  bool ok = true;
  if (const json* v = r.Member(*bin, "size", "/bin/size", true)) {
    std::optional<std::array<double, 3>> size = ReadSize(r, *v, "/bin/size", limits);
    ok = ok && size.has_value();
    if (size) given = *size;
  } else {
    ok = false;
  }
  if (const json* v = r.Member(*bin, "max_weight", "/bin/max_weight", false)) {
    std::optional<double> w = ReadWeight(r, *v, "/bin/max_weight");
    ok = ok && w.has_value();
    if (w) out.max_weight = *w;
  }
  if (!ok) return std::nullopt;
  return out;
}

ItemLine ReadItem(FieldReader& r, const json& v, const std::string& at, const OrderLimits& limits) {
  ItemLine line;
  if (!r.Object(v, at)) {
    line.valid = false;
    return line;
  }
  auto valid_if = [&](bool present) { line.valid = line.valid && present; };
  if (const json* f = r.Member(v, "sku", at + "/sku", true)) {
    std::optional<std::string> sku = r.Text(*f, at + "/sku", limits.max_sku_bytes, true);
    valid_if(sku.has_value());
    if (sku) line.item.sku = std::move(*sku);
  } else {
    line.valid = false;
  }
  if (const json* f = r.Member(v, "size", at + "/size", true)) {
    std::optional<std::array<double, 3>> size = ReadSize(r, *f, at + "/size", limits);
    valid_if(size.has_value());
    if (size) line.size = *size;
  } else {
    line.valid = false;
  }
  if (const json* f = r.Member(v, "quantity", at + "/quantity", false)) {
    std::optional<std::int64_t> q =
        r.Integer(*f, at + "/quantity", 1, limits.max_units,
                  "must be an integer in [1, " + std::to_string(limits.max_units) + "]");
    valid_if(q.has_value());
    if (q) line.item.quantity = *q;
  }
  if (const json* f = r.Member(v, "weight", at + "/weight", false)) {
    std::optional<double> w = ReadWeight(r, *f, at + "/weight");
    valid_if(w.has_value());
    if (w) line.item.weight = *w;
  }
  if (const json* f = r.Member(v, "rotation", at + "/rotation", false)) {
    std::optional<std::string> rot = r.OneOf(*f, at + "/rotation", {"any", "upright", "none"});
    valid_if(rot.has_value());
    if (rot) line.item.rotation = RotationFromName(*rot);
  }
  return line;
}

std::vector<ItemLine> ReadItems(FieldReader& r, const json& doc, const OrderLimits& limits) {
  std::vector<ItemLine> lines;
  const json* items = r.Member(doc, "items", "/items", true);
  if (!items) return lines;
  if (!items->is_array()) {
    r.Fail("/items", "must be an array");
    return lines;
  }
  if (items->empty()) r.Fail("/items", "must not be empty");
  if (static_cast<std::int64_t>(items->size()) > limits.max_item_types) {
    r.Fail("/items", "must have at most " + std::to_string(limits.max_item_types) + " entries");
  }
  std::int64_t units = 0;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const std::string at = "/items/" + std::to_string(i);
    lines.push_back(ReadItem(r, (*items)[i], at, limits));
    if (lines.back().valid) units += lines.back().item.quantity;
  }
  if (units > limits.max_units) {
    r.Fail("/items", "must have at most " + std::to_string(limits.max_units) +
                         " units in all (this order has " + std::to_string(units) + ")");
  }
  return lines;
}

PackingOptions ReadOptions(FieldReader& r, const json& doc) {
  PackingOptions out;
  const json* options = r.Member(doc, "options", "/options", false);
  if (!options || !r.Object(*options, "/options")) return out;
  if (const json* v = r.Member(*options, "min_support", "/options/min_support", false)) {
    if (auto s = r.NumberIn(*v, "/options/min_support", 0, 1, "must be a number in [0, 1]")) {
      out.min_support = *s;
    }
  }
  if (const json* v = r.Member(*options, "keep_order", "/options/keep_order", false)) {
    if (auto keep = r.Bool(*v, "/options/keep_order")) out.sort_items = !*keep;
  }
  return out;
}

// A plan names an item by sku and placed size, and reports sizes on the tick grid: two lines
// with the same sku and the same size there (as boxes) could not be told apart.
void RejectAmbiguousLines(FieldReader& r, const std::vector<ItemLine>& lines, const Order& order) {
  std::map<std::pair<std::string, Dims>, std::size_t> first_line;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    Dims box = lines[i].item.size;
    std::sort(box.begin(), box.end());
    auto [it, inserted] = first_line.emplace(std::make_pair(lines[i].item.sku, box), i);
    if (inserted) continue;
    std::array<double, 3> a = lines[i].size, b = order.item_sizes[it->second];
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    const std::string grid = a == b ? ""
                                    : " once rounded up to the " +
                                          FormatNumber(1 / order.ticks_per_unit) + " " +
                                          order.units + " grid";
    r.Fail("/items/" + std::to_string(i), "has the same sku and size as /items/" +
                                              std::to_string(it->second) + grid +
                                              " (merge the two lines or give them distinct skus)");
  }
}

}  // namespace

std::string PointerOf(const InstanceField& field) {
  using Part = InstanceField::Part;
  const std::string item = "/items/" + std::to_string(field.item);
  const std::string axis = "/" + std::to_string(field.axis);
  switch (field.part) {
    case Part::kNone: return "";
    case Part::kBinSize: return "/bin/size" + axis;
    case Part::kBinMaxWeight: return "/bin/max_weight";
    case Part::kItems: return "/items";
    case Part::kItemSize: return item + "/size" + axis;
    case Part::kItemQuantity: return item + "/quantity";
    case Part::kItemWeight: return item + "/weight";
    case Part::kOptionMinSupport: return "/options/min_support";
  }
  return "";
}

namespace {}  // namespace

std::optional<Order> ParseOrder(std::string_view json_text, ValidationErrors* errors,
                                const OrderLimits& limits) {
  ValidationErrors local;
  ValidationErrors& errs = errors ? *errors : local;
  errs = {};
  std::optional<json> document = ParseJsonText(json_text, limits.max_depth, &errs);
  if (!document) return std::nullopt;
  return ParseOrder(*document, &errs, limits);
}

std::optional<Order> ParseOrder(const json& doc, ValidationErrors* errors,
                                const OrderLimits& limits) {
  ValidationErrors local;
  ValidationErrors& errs = errors ? *errors : local;
  errs = {};
  FieldReader r(&errs, limits.max_errors);
  if (!doc.is_object()) {
    r.Fail("", "must be a JSON object");
    return std::nullopt;
  }
  Order order;
  ReadHeader(r, doc, limits, order);
  std::optional<BinType> bin = ReadBin(r, doc, limits, order.bin_size);
  std::vector<ItemLine> lines = ReadItems(r, doc, limits);
  PackingOptions options = ReadOptions(r, doc);
  if (r.failed()) {
    r.Finish();
    return std::nullopt;
  }

  std::vector<double> sizes(order.bin_size.begin(), order.bin_size.end());
  for (const ItemLine& line : lines) sizes.insert(sizes.end(), line.size.begin(), line.size.end());
  order.ticks_per_unit = ChooseTicksPerUnit(sizes);

  InstanceBuilder builder;
  for (int a = 0; a < 3; ++a) bin->size[a] = BinTicks(order.bin_size[a], order.ticks_per_unit);
  builder.SetBin(*bin).SetOptions(options);
  for (ItemLine& line : lines) {
    for (int a = 0; a < 3; ++a) line.item.size[a] = ItemTicks(line.size[a], order.ticks_per_unit);
    order.item_sizes.push_back(line.size);
  }
  RejectAmbiguousLines(r, lines, order);
  if (r.failed()) {
    r.Finish();
    return std::nullopt;
  }
  for (ItemLine& line : lines) builder.AddItem(std::move(line.item));
  InstanceField rejected;
  Result<Instance> instance = std::move(builder).Build(&rejected);
  if (!instance.ok()) {
    errs.errors.push_back(rejected.part == InstanceField::Part::kNone
                              ? FieldError{"", instance.status().message()}
                              : FieldError{PointerOf(rejected), rejected.problem});
    return std::nullopt;
  }
  order.instance = std::move(instance).value();
  return order;
}

}  // namespace jp::api
