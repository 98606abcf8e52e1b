#include "api/order_json.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "api/callback_url.h"
#include "api/json_fields.h"
#include "api/json_text.h"
#include "api/mesh_io.h"
#include "api/tick_grid.h"
#include "core/planners/heightmap/shaped.h"
#include "core/planners/registry.h"
#include "executor/cell/reference_cells.h"
#include "sim/simulate.h"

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

// items[].shape as read, in the order's units (scaled to ticks once the grid is known).
struct GivenShape {
  bool mesh = false;
  Primitive primitive;     // !mesh
  TriangleMesh triangles;  // mesh
};

// An item line as read, before the tick grid is known.
struct ItemLine {
  ItemType item;
  std::array<double, 3> size{};
  std::optional<GivenShape> shape;
  std::optional<ItemArticle> article;
  std::vector<std::string> barcodes;
  bool valid = true;
};

Rotation RotationFromName(const std::string& name) {
  if (name == "upright") return Rotation::kUpright;
  if (name == "none") return Rotation::kNone;
  return Rotation::kAny;
}

// items[].allowed_vertical: a non-empty set of the item's own axes, by name, each at most once.
std::optional<VerticalAxes> ReadAllowedVertical(FieldReader& r, const json& v,
                                                const std::string& at) {
  const std::string message = "must be a non-empty array of distinct axes \"x\", \"y\", \"z\"";
  if (!v.is_array() || v.empty() || v.size() > 3) {
    r.Fail(at, message);
    return std::nullopt;
  }
  VerticalAxes axes = 0;
  for (const json& name : v) {
    const std::string* s = name.is_string() ? &name.get_ref<const std::string&>() : nullptr;
    const int axis = !s ? -1 : *s == "x" ? 0 : *s == "y" ? 1 : *s == "z" ? 2 : -1;
    if (axis < 0 || (axes & (1u << axis)) != 0) {
      r.Fail(at, message);
      return std::nullopt;
    }
    axes = static_cast<VerticalAxes>(axes | (1u << axis));
  }
  return axes;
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
  if (const json* v = r.Member(doc, "callback_url", "/callback_url", false)) {
    if (auto s = r.Text(*v, "/callback_url", kMaxCallbackUrlBytes, true)) {
      std::string why;
      if (ParseCallbackUrl(*s, &why)) order.callback_url = *s;
      else r.Fail("/callback_url", why);
    }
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

// A cog_window as given, in the order's units; converted to ticks once the grid is known.
struct GivenCogWindow {
  std::array<double, 2> x{}, y{};
  double max_height_fraction = 1;
};

// [lo, hi] with 0 <= lo <= hi <= extent (the bin's, as given; 0: not known, not compared).
std::optional<std::array<double, 2>> ReadRange(FieldReader& r, const json& v, const std::string& at,
                                               double extent) {
  if (!v.is_array() || v.size() != 2) {
    r.Fail(at, "must be an array [lo, hi] of 2 numbers");
    return std::nullopt;
  }
  std::array<double, 2> range{};
  bool ok = true;
  for (int k = 0; k < 2; ++k) {
    const std::string bound = at + "/" + std::to_string(k);
    std::optional<double> n = r.Number(v[k], bound);
    if (!n) {
      ok = false;
    } else if (*n < 0 || (extent > 0 && *n > extent)) {
      r.Fail(bound, "must be in [0, " + FormatNumber(extent) + "] (inside the bin)");
      ok = false;
    } else {
      range[k] = *n;
    }
  }
  if (ok && range[0] > range[1]) {
    r.Fail(at, "must have lo <= hi");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return range;
}

std::optional<GivenCogWindow> ReadCogWindow(FieldReader& r, const json& v,
                                            const std::array<double, 3>& bin_size) {
  const std::string at = "/bin/cog_window";
  if (!r.Object(v, at)) return std::nullopt;
  GivenCogWindow out;
  bool ok = true;
  const char* const names[2] = {"x", "y"};
  for (int a = 0; a < 2; ++a) {
    const std::string axis = at + "/" + names[a];
    const json* f = r.Member(v, names[a], axis, true);
    std::optional<std::array<double, 2>> range;
    if (f) range = ReadRange(r, *f, axis, bin_size[a]);
    ok = ok && range.has_value();
    if (range) (a == 0 ? out.x : out.y) = *range;
  }
  if (const json* f = r.Member(v, "max_height_fraction", at + "/max_height_fraction", false)) {
    std::optional<double> fraction =
        r.NumberIn(*f, at + "/max_height_fraction", 0, 1, "must be a number in (0, 1]");
    if (fraction && *fraction == 0) {
      r.Fail(at + "/max_height_fraction", "must be a number in (0, 1]");
      fraction.reset();
    }
    ok = ok && fraction.has_value();
    if (fraction) out.max_height_fraction = *fraction;
  }
  if (!ok) return std::nullopt;
  return out;
}

// bin.overhang [x, y]: per side, in the order's units, each in [0, the bin's size on that axis]
// (0: not known, not compared).
std::optional<std::array<double, 2>> ReadOverhang(FieldReader& r, const json& v,
                                                  const std::array<double, 3>& bin_size) {
  const std::string at = "/bin/overhang";
  if (!v.is_array() || v.size() != 2) {
    r.Fail(at, "must be an array [x, y] of 2 numbers (per side)");
    return std::nullopt;
  }
  std::array<double, 2> out{};
  bool ok = true;
  for (int a = 0; a < 2; ++a) {
    const std::string component = at + "/" + std::to_string(a);
    std::optional<double> n = r.Number(v[a], component);
    if (!n) {
      ok = false;
    } else if (!(*n >= 0) || (bin_size[a] > 0 && *n > bin_size[a])) {
      r.Fail(component, "must be in [0, " + FormatNumber(bin_size[a]) +
                            "] (at most the bin's size on that axis)");
      ok = false;
    } else {
      out[a] = *n;
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<BinType> ReadBin(FieldReader& r, const json& doc, const OrderLimits& limits,
                               std::array<double, 3>& given,
                               std::optional<GivenCogWindow>& cog_window,
                               std::array<double, 2>& overhang) {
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
  if (const json* v = r.Member(*bin, "walls", "/bin/walls", false)) {
    std::optional<bool> walls = r.Bool(*v, "/bin/walls");
    ok = ok && walls.has_value();
    if (walls) out.walls = *walls;
  }
  if (const json* v = r.Member(*bin, "cog_window", "/bin/cog_window", false)) {
    cog_window = ReadCogWindow(r, *v, given);
    ok = ok && cog_window.has_value();
  }
  std::optional<std::string> kind;
  if (const json* v = r.Member(*bin, "kind", "/bin/kind", false)) {
    kind = r.OneOf(*v, "/bin/kind", {"bin", "pallet"});
    ok = ok && kind.has_value();
    if (kind == "pallet") out.kind = BinKind::kPallet;
  }
  if (const json* v = r.Member(*bin, "overhang", "/bin/overhang", false)) {
    std::optional<std::array<double, 2>> o = ReadOverhang(r, *v, given);
    ok = ok && o.has_value();
    if (o) overhang = *o;
    if (o && kind == "bin" && ((*o)[0] > 0 || (*o)[1] > 0)) {
      r.Fail("/bin/overhang", "must be [0, 0] for kind \"bin\" (overhang is for pallets)");
      ok = false;
    }
  }
  // A pallet (kind, or any overhang) has open sides: walls would stand where units protrude.
  const bool pallet = out.kind == BinKind::kPallet || overhang[0] > 0 || overhang[1] > 0;
  if (pallet && out.walls) {
    r.Fail("/bin/walls", "must be false for a pallet (open sides)");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

// items[].article: the VMAC article fields (id required).
std::optional<ItemArticle> ReadArticle(FieldReader& r, const json& v, const std::string& at,
                                       const OrderLimits& limits) {
  if (!r.Object(v, at)) return std::nullopt;
  ItemArticle article;
  bool ok = true;
  auto text = [&](const char* key, std::size_t max_bytes, bool required, std::string& out) {
    const std::string field = at + "/" + key;
    const json* f = r.Member(v, key, field, required);
    if (!f) {
      ok = ok && !required;
      return;
    }
    std::optional<std::string> s = r.Text(*f, field, max_bytes, required);
    ok = ok && s.has_value();
    if (s) out = std::move(*s);
  };
  text("id", limits.max_sku_bytes, true, article.id);
  text("description", limits.max_description_bytes, false, article.description);
  text("type", limits.max_sku_bytes, false, article.type);
  text("family", limits.max_sku_bytes, false, article.family);
  if (!ok) return std::nullopt;
  return article;
}

// items[].barcodes: one non-empty string per unit.
std::optional<std::vector<std::string>> ReadBarcodes(FieldReader& r, const json& v,
                                                     const std::string& at, std::int64_t quantity,
                                                     const OrderLimits& limits) {
  if (!v.is_array()) {
    r.Fail(at, "must be an array of strings");
    return std::nullopt;
  }
  if (static_cast<std::int64_t>(v.size()) != quantity) {
    r.Fail(at, "must hold as many barcodes as the line's quantity (" + std::to_string(quantity) +
                   "), not " + std::to_string(v.size()));
    return std::nullopt;
  }
  std::vector<std::string> codes;
  bool ok = true;
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::optional<std::string> s =
        r.Text(v[i], at + "/" + std::to_string(i), limits.max_sku_bytes, true);
    ok = ok && s.has_value();
    if (s) codes.push_back(std::move(*s));
  }
  if (!ok) return std::nullopt;
  return codes;
}

// items[].shape: {"primitive": "cylinder", "radius": r, "height": h} (sphere: radius; torus:
// radius, tube; l-block: size [x, y, z], thickness) or {"mesh": {"format": "stl", "data": b64}}.
std::optional<GivenShape> ReadShape(FieldReader& r, const json& v, const std::string& at,
                                    const OrderLimits& limits) {
  if (!r.Object(v, at)) return std::nullopt;
  const json* primitive = r.Member(v, "primitive", at + "/primitive", false);
  const json* mesh = r.Member(v, "mesh", at + "/mesh", false);
  if ((primitive == nullptr) == (mesh == nullptr)) {
    r.Fail(at, "must have exactly one of primitive, mesh");
    return std::nullopt;
  }
  GivenShape out;
  bool ok = true;
  auto length = [&](const char* key, double& to) {
    const std::string where = at + "/" + key;
    const json* f = r.Member(v, key, where, true);
    if (!f) {
      ok = false;
      return;
    }
    std::optional<double> x =
        r.NumberIn(*f, where, 0, limits.max_extent,
                   "must be a number in (0, " + FormatNumber(limits.max_extent) + "]");
    if (x && *x == 0) {
      r.Fail(where, "must be > 0");
      x.reset();
    }
    ok = ok && x.has_value();
    if (x) to = *x;
  };
  if (primitive) {
    std::optional<std::string> kind =
        r.OneOf(*primitive, at + "/primitive", {"cylinder", "sphere", "torus", "l-block"});
    if (!kind) return std::nullopt;
    Primitive& p = out.primitive;
    if (*kind == "cylinder") {
      p.kind = PrimitiveKind::kCylinder;
      length("radius", p.radius);
      length("height", p.height);
    } else if (*kind == "sphere") {
      p.kind = PrimitiveKind::kSphere;
      length("radius", p.radius);
    } else if (*kind == "torus") {
      p.kind = PrimitiveKind::kTorus;
      length("radius", p.radius);
      length("tube", p.tube);
      if (ok && p.tube >= p.radius) {
        r.Fail(at + "/tube", "must be less than radius");
        ok = false;
      }
    } else {
      p.kind = PrimitiveKind::kLBlock;
      if (const json* f = r.Member(v, "size", at + "/size", true)) {
        std::optional<std::array<double, 3>> size = ReadSize(r, *f, at + "/size", limits);
        ok = ok && size.has_value();
        if (size) p.size = *size;
      } else {
        ok = false;
      }
      length("thickness", p.thickness);
      if (ok && (p.thickness > p.size[0] || p.thickness > p.size[2])) {
        r.Fail(at + "/thickness", "must be at most size[0] and size[2]");
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return out;
  }
  const std::string m = at + "/mesh";
  if (!r.Object(*mesh, m)) return std::nullopt;
  const json* format = r.Member(*mesh, "format", m + "/format", true);
  const json* data = r.Member(*mesh, "data", m + "/data", true);
  if (!format || !data) return std::nullopt;
  std::optional<std::string> kind = r.OneOf(*format, m + "/format", {"stl", "obj", "ply"});
  std::optional<std::string> text = r.String(*data, m + "/data");
  if (!kind || !text) return std::nullopt;
  Result<std::string> bytes = DecodeBase64(*text);
  if (!bytes.ok()) {
    r.Fail(m + "/data", bytes.status().message());
    return std::nullopt;
  }
  Result<TriangleMesh> triangles = ParseMesh(*kind, *bytes);
  if (!triangles.ok()) {
    r.Fail(m + "/data", triangles.status().message());
    return std::nullopt;
  }
  for (const auto& q : triangles->points) {
    for (double c : q) {
      if (!(std::fabs(c) <= limits.max_extent)) {
        r.Fail(m + "/data", "has a coordinate beyond +-" + FormatNumber(limits.max_extent));
        return std::nullopt;
      }
    }
  }
  out.mesh = true;
  out.triangles = std::move(triangles).value();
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
  const json* shape = r.Member(v, "shape", at + "/shape", false);
  if (shape) {
    line.shape = ReadShape(r, *shape, at + "/shape", limits);
    valid_if(line.shape.has_value());
    // The voxel model's box is the size, its poses the rotations.
    for (const char* key : {"size", "rotation", "allowed_vertical"}) {
      if (v.is_object() && v.contains(key)) {
        r.Fail(at + "/" + key, "must be omitted for an item with a shape");
        line.valid = false;
      }
    }
  } else if (const json* f = r.Member(v, "size", at + "/size", true)) {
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
  // It narrows rotation any (or absent); upright already says ["z"], none forbids every turn.
  if (const json* f = r.Member(v, "allowed_vertical", at + "/allowed_vertical", false)) {
    std::optional<VerticalAxes> axes = ReadAllowedVertical(r, *f, at + "/allowed_vertical");
    valid_if(axes.has_value());
    if (axes && line.item.rotation == Rotation::kNone) {
      r.Fail(at + "/allowed_vertical", "cannot be combined with rotation \"none\"");
      line.valid = false;
    } else if (axes && line.item.rotation == Rotation::kUpright && *axes != 0b100) {
      r.Fail(at + "/allowed_vertical", "with rotation \"upright\" must be [\"z\"]");
      line.valid = false;
    } else if (axes) {
      line.item.allowed_vertical = *axes;
    }
  }
  if (const json* f = r.Member(v, "max_load", at + "/max_load", false)) {
    std::optional<double> load = ReadWeight(r, *f, at + "/max_load");
    valid_if(load.has_value());
    if (load) line.item.max_load = *load;
  }
  if (const json* f = r.Member(v, "pick_class", at + "/pick_class", false)) {
    std::optional<std::int64_t> c =
        r.Integer(*f, at + "/pick_class", 1, kMaxPickClass,
                  "must be an integer in [1, " + std::to_string(kMaxPickClass) + "]");
    valid_if(c.has_value());
    if (c) line.item.pick_class = static_cast<int>(*c);
  }
  if (const json* f = r.Member(v, "stackable", at + "/stackable", false)) {
    std::optional<bool> stackable = r.Bool(*f, at + "/stackable");
    valid_if(stackable.has_value());
    if (stackable) line.item.stackable = *stackable;
  }
  if (const json* f = r.Member(v, "article", at + "/article", false)) {
    line.article = ReadArticle(r, *f, at + "/article", limits);
    valid_if(line.article.has_value());
  }
  if (const json* f = r.Member(v, "barcodes", at + "/barcodes", false)) {
    std::optional<std::vector<std::string>> codes =
        ReadBarcodes(r, *f, at + "/barcodes", line.item.quantity, limits);
    valid_if(codes.has_value());
    if (codes) line.barcodes = std::move(*codes);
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

// The options as given: com_margin stays in mm until the tick grid is known.
struct GivenOptions {
  PackingOptions packing;
  double com_margin_mm = 5;
  bool simulate = false;
  double shake_g = 0.2;
  LayeredParams layered;  // height_tolerance still in mm (layered_tolerance_mm)
  double layered_tolerance_mm = 0;
  HeightmapParams heightmap;  // resolution still in mm (heightmap_resolution_mm)
  double heightmap_resolution_mm = 0;
  double voxel_mm = kDefaultVoxelMm;  // items[].shape's voxel edge
  QuasiOnlineParams quasi_online;
  std::string cell;                          // options.cell
  std::optional<Quality> quality;            // options.quality
  std::chrono::milliseconds search_time{0};  // options.time_budget_ms
  Objective objective = Objective::kMinBins;
};

// options.quasi_online: the quasi-online policy's parameters (README "The JSON contract").
void ReadQuasiOnline(FieldReader& r, const json& v, GivenOptions& out) {
  if (!r.Object(v, "/options/quasi_online")) return;
  struct Field {
    const char* key;
    std::int64_t lo, hi;
  };
  for (const Field& f : {Field{"lookahead", 0, kMaxQuasiOnlineLookahead},
                         Field{"decision_budget_ms", 1, kMaxDecisionBudgetMs},
                         Field{"window_units", 0, kMaxWindowUnits}}) {
    const std::string path = std::string("/options/quasi_online/") + f.key;
    const json* given = r.Member(v, f.key, path, false);
    if (!given) continue;
    const auto n = r.Integer(
        *given, path, f.lo, f.hi,
        "must be an integer in [" + std::to_string(f.lo) + ", " + std::to_string(f.hi) + "]");
    if (!n) continue;
    if (f.key[0] == 'l') {
      out.quasi_online.lookahead = static_cast<int>(*n);
    } else if (f.key[0] == 'd') {
      out.quasi_online.decision_budget = std::chrono::milliseconds(*n);
    } else {
      out.quasi_online.window_units = static_cast<int>(*n);
    }
  }
}

// options.heightmap: the heightmap planner's parameters (README "The JSON contract").
void ReadHeightmap(FieldReader& r, const json& v, GivenOptions& out) {
  if (!r.Object(v, "/options/heightmap")) return;
  auto member = [&](const char* key) {
    return r.Member(v, key, std::string("/options/heightmap/") + key, false);
  };
  if (const json* f = member("resolution")) {
    if (auto mm = r.NumberIn(*f, "/options/heightmap/resolution", 0, kMaxHeightmapResolutionMm,
                             "must be a number in [0, " + FormatNumber(kMaxHeightmapResolutionMm) +
                                 "] (mm; 0: automatic)")) {
      out.heightmap_resolution_mm = *mm;
    }
  }
  if (const json* f = member("candidates")) {
    if (auto n = r.Integer(
            *f, "/options/heightmap/candidates", 1, kMaxHeightmapCandidates,
            "must be an integer in [1, " + std::to_string(kMaxHeightmapCandidates) + "]")) {
      out.heightmap.candidates = static_cast<int>(*n);
    }
  }
  for (const char* key : {"c", "beta"}) {
    if (const json* f = member(key)) {
      if (auto w =
              r.NumberIn(*f, std::string("/options/heightmap/") + key, 0, kMaxHeightmapWeight,
                         "must be a number in [0, " + FormatNumber(kMaxHeightmapWeight) + "]")) {
        (key[0] == 'c' ? out.heightmap.c : out.heightmap.beta) = *w;
      }
    }
  }
}

// options.layered: the layered planner's parameters (README "The JSON contract").
void ReadLayered(FieldReader& r, const json& v, GivenOptions& out) {
  if (!r.Object(v, "/options/layered")) return;
  auto member = [&](const char* key) {
    return r.Member(v, key, std::string("/options/layered/") + key, false);
  };
  if (const json* t = member("height_tolerance")) {
    if (auto mm = r.NumberIn(
            *t, "/options/layered/height_tolerance", 0, kMaxLayeredHeightToleranceMm,
            "must be a number in [0, " + FormatNumber(kMaxLayeredHeightToleranceMm) + "] (mm)")) {
      out.layered_tolerance_mm = *mm;
    }
  }
  if (const json* f = member("layer_fill")) {
    const char* message = "must be a number in (0, 1]";
    auto fill = r.NumberIn(*f, "/options/layered/layer_fill", 0, 1, message);
    if (fill && *fill == 0) {
      r.Fail("/options/layered/layer_fill", message);
    } else if (fill) {
      out.layered.layer_fill = *fill;
    }
  }
  if (const json* list = member("variants")) {
    if (!list->is_array()) {
      r.Fail("/options/layered/variants", "must be an array of variant family names");
    } else {
      std::uint32_t families = 0;
      for (std::size_t k = 0; k < list->size(); ++k) {
        const std::string at = "/options/layered/variants/" + std::to_string(k);
        const std::optional<std::string> name = r.String((*list)[k], at);
        if (!name) continue;
        bool known = false;
        std::string names;
        for (const LayeredFamilyName& n : kLayeredFamilyNames) {
          if (n.name == *name) {
            families |= n.family;
            known = true;
          }
          names += names.empty() ? "" : ", ";
          names += n.name;
        }
        if (!known) r.Fail(at, "must be one of " + names);
      }
      out.layered.variants = families;
    }
  }
  if (const json* j = member("whole_order_jampack")) {
    if (auto on = r.Bool(*j, "/options/layered/whole_order_jampack")) {
      out.layered.whole_order_jampack = *on;
    }
  }
}

GivenOptions ReadOptions(FieldReader& r, const json& doc) {
  GivenOptions out;
  const json* options = r.Member(doc, "options", "/options", false);
  if (!options || !r.Object(*options, "/options")) return out;
  auto member = [&](const char* key) {
    return r.Member(*options, key, std::string("/options/") + key, false);
  };
  if (const json* v = member("min_support")) {
    if (auto s = r.NumberIn(*v, "/options/min_support", 0, 1, "must be a number in [0, 1]")) {
      out.packing.min_support = *s;
    }
  }
  if (const json* v = member("keep_order")) {
    if (auto keep = r.Bool(*v, "/options/keep_order")) out.packing.sort_items = !*keep;
  }
  if (const json* v = member("cell")) {
    std::string names;
    for (const std::string& n : exec::ReferenceCellNames())
      names += (names.empty() ? "" : ", ") + n;
    if (auto name = r.String(*v, "/options/cell")) {
      if (exec::ReferenceCell(*name) || IsStoredCellId(*name)) {
        out.cell = *name;
      } else {
        r.Fail("/options/cell",
               "must be one of " + names +
                   " (the reference cells) or a stored cell's id (POST /v1/cells)");
      }
    }
  }
  if (const json* v = member("buffer")) {
    if (auto b = r.NumberIn(*v, "/options/buffer", 0, kMaxBuffer,
                            "must be a number in [0, " + FormatNumber(kMaxBuffer) + "]")) {
      out.packing.buffer = *b;
    }
  }
  StabilityOptions& st = out.packing.stability;
  if (const json* v = member("stability")) {
    if (auto level = r.OneOf(*v, "/options/stability", {"support", "com", "equilibrium"})) {
      st.level = *level == "com"           ? StabilityLevel::kCom
                 : *level == "equilibrium" ? StabilityLevel::kEquilibrium
                                           : StabilityLevel::kSupport;
    }
  }
  if (const json* v = member("com_margin")) {
    if (auto mm =
            r.NumberIn(*v, "/options/com_margin", 0, kMaxComMarginMm,
                       "must be a number in [0, " + FormatNumber(kMaxComMarginMm) + "] (mm)")) {
      out.com_margin_mm = *mm;
    }
  }
  if (const json* v = member("friction")) {
    const std::string message = "must be a number in (0, " + FormatNumber(kMaxFriction) + "]";
    auto mu = r.NumberIn(*v, "/options/friction", 0, kMaxFriction, message);
    if (mu && *mu == 0) {
      r.Fail("/options/friction", message);
    } else if (mu) {
      st.friction = *mu;
    }
  }
  if (const json* v = member("lateral_g")) {
    if (auto g = r.NumberIn(*v, "/options/lateral_g", 0, kMaxLateralG,
                            "must be a number in [0, " + FormatNumber(kMaxLateralG) + "]")) {
      st.lateral_g = *g;
    }
  }
  if (const json* v = member("lateral_margin")) {
    if (auto g = r.NumberIn(*v, "/options/lateral_margin", 0, kMaxLateralMargin,
                            "must be a number in [0, " + FormatNumber(kMaxLateralMargin) + "]")) {
      st.lateral_margin = *g;
    }
  }
  if (const json* v = member("simulate")) {
    if (auto simulate = r.Bool(*v, "/options/simulate")) out.simulate = *simulate;
  }
  if (const json* v = member("voxel_mm")) {
    if (auto mm = r.NumberIn(*v, "/options/voxel_mm", kMinVoxelMm, kMaxVoxelMm,
                             "must be a number in [" + FormatNumber(kMinVoxelMm) + ", " +
                                 FormatNumber(kMaxVoxelMm) + "] (mm)")) {
      out.voxel_mm = *mm;
    }
  }
  if (const json* v = member("objective")) {
    if (auto objective = r.OneOf(*v, "/options/objective", {"min_bins", "max_volume"})) {
      out.objective = *objective == "max_volume" ? Objective::kMaxVolume : Objective::kMinBins;
    }
  }
  if (const json* v = member("layered")) ReadLayered(r, *v, out);
  if (const json* v = member("heightmap")) ReadHeightmap(r, *v, out);
  if (const json* v = member("quasi_online")) ReadQuasiOnline(r, *v, out);
  if (const json* v = member("shake_g")) {
    if (auto g = r.NumberIn(*v, "/options/shake_g", 0, kMaxShakeG,
                            "must be a number in [0, " + FormatNumber(kMaxShakeG) + "]")) {
      out.shake_g = *g;
    }
  }
  if (const json* v = member("quality")) {
    if (auto q = r.OneOf(*v, "/options/quality", {"fast", "balanced", "best"})) {
      for (std::size_t k = 0; k < std::size(kQualityNames); ++k) {
        if (*q == kQualityNames[k]) out.quality = static_cast<Quality>(k);
      }
    }
  }
  if (const json* v = member("time_budget_ms")) {
    if (auto ms =
            r.Integer(*v, "/options/time_budget_ms", 1, kMaxSearchTimeMs,
                      "must be an integer in [1, " + std::to_string(kMaxSearchTimeMs) + "] (ms)")) {
      out.search_time = std::chrono::milliseconds(*ms);
    }
  }
  return out;
}

// How many millimetres one unit is.
double MmPerUnit(const std::string& units) {
  if (units == "cm") return 10;
  if (units == "m") return 1000;
  if (units == "in") return 25.4;
  return 1;
}

// The window on the tick grid: lo rounded up, hi down, so every grid point in it lies in the
// given window; an empty result is an error at the axis's pointer.
std::optional<CogWindow> CogWindowTicks(FieldReader& r, const GivenCogWindow& given,
                                        const Order& order) {
  const double tpu = order.ticks_per_unit;
  CogWindow w;
  w.x_lo = ItemTicks(given.x[0], tpu);
  w.x_hi = BinTicks(given.x[1], tpu);
  w.y_lo = ItemTicks(given.y[0], tpu);
  w.y_hi = BinTicks(given.y[1], tpu);
  w.max_height_fraction = given.max_height_fraction;
  const std::string tick = FormatNumber(1 / tpu) + " " + order.units;
  if (w.x_lo > w.x_hi) r.Fail("/bin/cog_window/x", "holds no point of the " + tick + " grid");
  if (w.y_lo > w.y_hi) r.Fail("/bin/cog_window/y", "holds no point of the " + tick + " grid");
  if (w.x_lo > w.x_hi || w.y_lo > w.y_hi) return std::nullopt;
  return w;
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
  // Appended rather than "/" + to_string(...), which trips GCC 12's -Wrestrict false positive.
  std::string item = "/items/", axis = "/";
  item += std::to_string(field.item);
  axis += std::to_string(field.axis);
  switch (field.part) {
    case Part::kNone: return "";
    case Part::kBinSize: return "/bin/size" + axis;
    case Part::kBinMaxWeight: return "/bin/max_weight";
    case Part::kItems: return "/items";
    case Part::kItemSize: return item + "/size" + axis;
    case Part::kItemQuantity: return item + "/quantity";
    case Part::kItemWeight: return item + "/weight";
    case Part::kItemMaxLoad: return item + "/max_load";
    case Part::kItemPickClass: return item + "/pick_class";
    case Part::kBinCogWindow: return "/bin/cog_window";
    case Part::kBinOverhang: return "/bin/overhang" + axis;
    case Part::kOptionMinSupport: return "/options/min_support";
    case Part::kOptionComMargin: return "/options/com_margin";
    case Part::kOptionFriction: return "/options/friction";
    case Part::kOptionLateralG: return "/options/lateral_g";
    case Part::kOptionLateralMargin: return "/options/lateral_margin";
    case Part::kItemShape: return item + "/shape";
    case Part::kOptionBuffer: return "/options/buffer";
    case Part::kItemAllowedVertical: return item + "/allowed_vertical";
  }
  return "";
}

double TicksPerMm(const Order& order) { return order.ticks_per_unit / MmPerUnit(order.units); }

bool IsStoredCellId(std::string_view id) {
  return id.size() == 33 && id[0] == 'c' && std::all_of(id.begin() + 1, id.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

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
  std::optional<GivenCogWindow> cog_window;
  std::optional<BinType> bin =
      ReadBin(r, doc, limits, order.bin_size, cog_window, order.bin_overhang);
  std::vector<ItemLine> lines = ReadItems(r, doc, limits);
  GivenOptions options = ReadOptions(r, doc);
  if (r.failed()) {
    r.Finish();
    return std::nullopt;
  }

  // A cell's reach the planner would not consult is refused, never dropped (docs/planners.md).
  if (!options.cell.empty()) {
    const bool shaped_items =
        std::any_of(lines.begin(), lines.end(), [](const ItemLine& l) { return l.shape; });
    if (shaped_items) {
      r.Fail("/options/cell",
             "is not offered for items with a shape yet (the heightmap "
             "planner does not consult the cell's reach)");
    } else if (!ConsultsPlacementPredicate(order.planner)) {
      r.Fail("/options/cell", std::string("is not consulted by the ") + PlannerName(order.planner) +
                                  " planner yet; use jampack, ep-ffd or auto");
    } else if (cog_window) {
      r.Fail("/options/cell", "is not offered with bin.cog_window yet");
    }
    if (r.failed()) {
      r.Finish();
      return std::nullopt;
    }
  }
  // An objective the planner does not offer is refused, never dropped (docs/planners.md).
  if (options.objective == Objective::kMaxVolume && !SupportsMaxVolume(order.planner)) {
    r.Fail("/options/objective", std::string("max_volume is offered by the jampack and ep-ffd "
                                             "planners only, not by ") +
                                     PlannerName(order.planner));
    r.Finish();
    return std::nullopt;
  }
  order.objective = options.objective;
  // A planning buffer the planner would ignore is refused, never dropped (docs/planners.md).
  if (options.packing.buffer > 0) {
    const bool shaped_items =
        std::any_of(lines.begin(), lines.end(), [](const ItemLine& l) { return l.shape; });
    if (shaped_items) {
      r.Fail("/options/buffer",
             "is not offered for items with a shape yet (voxel plans reserve none)");
    } else if (cog_window) {
      r.Fail("/options/buffer", "is not offered with bin.cog_window yet");
    }
    if (r.failed()) {
      r.Finish();
      return std::nullopt;
    }
  }

  if (std::any_of(lines.begin(), lines.end(), [](const ItemLine& l) { return l.shape; })) {
    // Voxel plans: the heightmap planner only (the default then), without the box-only rules.
    if (!doc.contains("planner")) {
      order.planner = Planner::kHeightmap;
    } else if (order.planner != Planner::kHeightmap) {
      r.Fail("/planner",
             "must be heightmap (or omitted) when items have a shape: the other "
             "planners plan cuboids only");
    }
    if (options.packing.stability.level == StabilityLevel::kEquilibrium) {
      r.Fail("/options/stability",
             "equilibrium is not offered for items with a shape (voxel contacts are not planar "
             "faces); use support or com");
    }
    if (bin && bin->kind == BinKind::kPallet) {
      r.Fail("/bin/kind", "must be bin when items have a shape");
    } else if (order.bin_overhang[0] > 0 || order.bin_overhang[1] > 0) {
      r.Fail("/bin/overhang", "must be omitted when items have a shape");
    }
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const std::string at = "/items/" + std::to_string(i);
      if (std::isfinite(lines[i].item.max_load)) {
        r.Fail(at + "/max_load", "is not offered in orders with shaped items");
      }
      if (!lines[i].item.stackable) {
        r.Fail(at + "/stackable", "is not offered in orders with shaped items");
      }
      if (lines[i].item.pick_class != 0) {
        r.Fail(at + "/pick_class", "is not offered in orders with shaped items");
      }
    }
    if (options.simulate) r.Fail("/options/simulate", "is not offered for items with a shape");
    if (cog_window) r.Fail("/bin/cog_window", "is not offered for items with a shape");
    if (r.failed()) {
      r.Finish();
      return std::nullopt;
    }
  }

  // The overhang is a length of the plan's geometry too: whole on the grid when it can be.
  std::vector<double> sizes(order.bin_size.begin(), order.bin_size.end());
  for (double o : order.bin_overhang) {
    if (o > 0) sizes.push_back(o);
  }
  for (const ItemLine& line : lines) {
    if (!line.shape) sizes.insert(sizes.end(), line.size.begin(), line.size.end());
  }
  const bool shaped = std::any_of(lines.begin(), lines.end(),
                                  [](const ItemLine& l) { return l.shape.has_value(); });
  // Voxels are whole ticks when they can be: the edge is a length of the plan's geometry.
  if (shaped) sizes.push_back(options.voxel_mm / MmPerUnit(order.units));
  order.ticks_per_unit = ChooseTicksPerUnit(sizes);

  InstanceBuilder builder;
  for (int a = 0; a < 3; ++a) bin->size[a] = BinTicks(order.bin_size[a], order.ticks_per_unit);
  // Rounded down like the bin: the allowance applied is never more than the one given.
  for (int a = 0; a < 2; ++a) {
    bin->overhang[a] = BinTicks(order.bin_overhang[a], order.ticks_per_unit);
  }
  if (cog_window) bin->cog_window = CogWindowTicks(r, *cog_window, order);
  // Rounded up: the margin applied is never less than the one asked for.
  options.packing.stability.com_margin = ItemTicks(options.com_margin_mm, TicksPerMm(order));
  order.simulate = options.simulate;
  order.shake_g = options.shake_g;
  order.cell = options.cell;
  order.quality = options.quality;
  order.search_time = options.search_time;
  order.layered = options.layered;
  // Rounded down: articles further apart than asked never share a layer.
  order.layered.height_tolerance =
      static_cast<Length>(std::floor(options.layered_tolerance_mm * TicksPerMm(order) + 1e-9));
  order.heightmap = options.heightmap;
  order.quasi_online = options.quasi_online;
  // Rounded up (a cell is never finer than asked); a positive resolution is at least a tick.
  order.heightmap.resolution =
      options.heightmap_resolution_mm > 0
          ? std::max<Length>(1, ItemTicks(options.heightmap_resolution_mm, TicksPerMm(order)))
          : 0;
  builder.SetBin(*bin).SetOptions(options.packing);
  const Length voxel = std::max<Length>(1, ItemTicks(options.voxel_mm, TicksPerMm(order)));
  order.voxel_mm = options.voxel_mm;
  if (shaped && !NewShapedBin(bin->size, voxel)) {
    r.Fail("/options/voxel_mm", "gives the bin more than " + std::to_string(kMaxHeightmapCells) +
                                    " voxels a side: use a larger voxel");
    r.Finish();
    return std::nullopt;
  }
  double mesh_tests = 0, voxel_tests = 0;  // inside tests the voxel models will take
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ItemLine& line = lines[i];
    if (!line.shape) continue;
    const std::string at = "/items/" + std::to_string(i) + "/shape";
    const double tpu = order.ticks_per_unit;
    Result<ShapeSource> source = Status::Ok();
    if (line.shape->mesh) {
      TriangleMesh scaled = line.shape->triangles;
      for (auto& q : scaled.points) {
        for (double& c : q) c *= tpu;
      }
      source = MeshSource(scaled);
    } else {
      Primitive p = line.shape->primitive;
      for (double* x :
           {&p.radius, &p.height, &p.tube, &p.thickness, &p.size[0], &p.size[1], &p.size[2]}) {
        *x *= tpu;
      }
      source = PrimitiveSource(p);
    }
    if (source.ok()) {
      // What voxelizing costs, bounded per order before it is spent: every pose's grid fits in
      // the cube of the hull's diagonal; a mesh's inside test is far dearer than a primitive's.
      Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
      for (const Vec3& q : source->hull_points) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      const double side = (hi - lo).norm() / static_cast<double>(voxel) + 1;
      const double tests = side * side * side * (kMaxRestingFaces * kYawSteps + 2);
      (line.shape->mesh ? mesh_tests : voxel_tests) += tests;
      if (mesh_tests > static_cast<double>(limits.max_mesh_voxel_tests) ||
          voxel_tests > static_cast<double>(limits.max_voxel_tests)) {
        r.Fail(at,
               "the order's shapes need more voxels than an order may (README \"Limits\"): "
               "use a larger voxel_mm or fewer shaped lines");
        break;
      }
    }
    Result<Shape> built = source.ok() ? BuildShape(*source, voxel) : Result<Shape>(source.status());
    if (!built.ok()) {
      r.Fail(at, built.status().message());
      continue;
    }
    const Dims box = built->poses[0].Extent(voxel);
    for (int a = 0; a < 3; ++a) {
      line.item.size[a] = box[a];
      line.size[a] = static_cast<double>(box[a]) / tpu;
    }
    line.item.rotation = Rotation::kNone;
    line.item.shape = std::make_shared<const Shape>(std::move(built).value());
  }
  if (r.failed()) {
    r.Finish();
    return std::nullopt;
  }
  for (ItemLine& line : lines) {
    if (line.shape) {
      order.item_sizes.push_back(line.size);
      order.item_articles.push_back(std::move(line.article));
      order.item_barcodes.push_back(std::move(line.barcodes));
      continue;
    }
    for (int a = 0; a < 3; ++a) line.item.size[a] = ItemTicks(line.size[a], order.ticks_per_unit);
    order.item_sizes.push_back(line.size);
    order.item_articles.push_back(std::move(line.article));
    order.item_barcodes.push_back(std::move(line.barcodes));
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
  static_assert(OrderLimits{}.max_simulated_units <= sim::kMaxBodies);
  // The simulation's wall time grows with the bodies in a bin (sim::kMaxBodies); bounding the
  // order bounds every bin.
  if (order.simulate && instance->total_units() > limits.max_simulated_units) {
    errs.errors.push_back({"/options/simulate", "an order to simulate holds at most " +
                                                    std::to_string(limits.max_simulated_units) +
                                                    " units"});
    return std::nullopt;
  }
  order.instance = std::move(instance).value();
  return order;
}

}  // namespace jp::api
