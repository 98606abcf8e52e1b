// VMAC order.xml / packlist.xml with libxml2. Reading is bounded before libxml2 sees the text
// (size), and while walking the tree (depth, counts, string bytes); DTDs are refused, entities
// are never substituted and the network is never used.
#include "api/vmac_xml.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "api/json_fields.h"
#include "api/tick_grid.h"

namespace jp::api {

using nlohmann::json;

bool LooksLikeXml(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && text[first] == '<';
}

namespace {

struct DocFree {
  void operator()(xmlDoc* d) const { xmlFreeDoc(d); }
};
using DocPtr = std::unique_ptr<xmlDoc, DocFree>;

std::string_view Name(const xmlNode* n) { return reinterpret_cast<const char*>(n->name); }

// Element children named `name` (local name; namespaces are ignored).
std::vector<xmlNode*> Children(const xmlNode* parent, std::string_view name) {
  std::vector<xmlNode*> out;
  for (xmlNode* c = parent->children; c; c = c->next) {
    if (c->type == XML_ELEMENT_NODE && Name(c) == name) out.push_back(c);
  }
  return out;
}

xmlNode* Child(const xmlNode* parent, std::string_view name) {
  for (xmlNode* c = parent->children; c; c = c->next) {
    if (c->type == XML_ELEMENT_NODE && Name(c) == name) return c;
  }
  return nullptr;
}

// Deepest element nesting below (and including) `n`, stopping once over `limit`.
int Depth(const xmlNode* n, int limit, int depth = 1) {
  int deepest = depth;
  for (const xmlNode* c = n->children; c && deepest <= limit; c = c->next) {
    if (c->type == XML_ELEMENT_NODE) deepest = std::max(deepest, Depth(c, limit, depth + 1));
  }
  return deepest;
}

// Collects "element path: message" errors, at most max_errors of them (then one count).
class XmlReader {
 public:
  XmlReader(ValidationErrors* errors, const OrderLimits& limits)
      : errors_(errors), limits_(limits) {}

  void Fail(const std::string& path, std::string message) {
    if (++count_ <= limits_.max_errors) errors_->errors.push_back({path, std::move(message)});
  }
  bool failed() const { return count_ > 0; }
  void Finish() {
    if (count_ > limits_.max_errors) {
      errors_->errors.push_back(
          {"", std::to_string(count_ - limits_.max_errors) + " more errors not shown"});
    }
  }
  const OrderLimits& limits() const { return limits_; }

  // The child `name` of `parent` (at `path`), or nullptr ("is required" if required).
  xmlNode* Need(const xmlNode* parent, const std::string& path, std::string_view name,
                bool required = true) {
    xmlNode* c = Child(parent, name);
    if (!c && required) Fail(path + "/" + std::string(name), "is required");
    return c;
  }

  // The text of a leaf element: at most max_bytes, no control characters, non-empty if asked.
  std::optional<std::string> Text(const xmlNode* n, const std::string& path, std::size_t max_bytes,
                                  bool non_empty) {
    for (const xmlNode* c = n->children; c; c = c->next) {
      if (c->type == XML_ELEMENT_NODE) {
        Fail(path, "must hold text, not elements");
        return std::nullopt;
      }
      if (c->type == XML_ENTITY_REF_NODE) {
        Fail(path, "must not hold entity references");
        return std::nullopt;
      }
    }
    xmlChar* raw = xmlNodeGetContent(n);
    std::string text = raw ? reinterpret_cast<const char*>(raw) : "";
    xmlFree(raw);
    // Surrounding blanks are layout (the competition's files write "<Length> 406</Length>").
    const std::size_t b = text.find_first_not_of(" \t\r\n");
    const std::size_t e = text.find_last_not_of(" \t\r\n");
    text = b == std::string::npos ? "" : text.substr(b, e - b + 1);
    if (text.size() > max_bytes) {
      Fail(path, "must be at most " + std::to_string(max_bytes) + " bytes");
      return std::nullopt;
    }
    if (non_empty && text.empty()) {
      Fail(path, "must not be empty");
      return std::nullopt;
    }
    for (unsigned char ch : text) {
      if (ch < 0x20 || ch == 0x7F) {
        Fail(path, "must not contain control characters");
        return std::nullopt;
      }
    }
    return text;
  }

  // A finite decimal number in [lo, hi].
  std::optional<double> Number(const xmlNode* n, const std::string& path, double lo, double hi,
                               const std::string& range) {
    std::optional<std::string> text = Text(n, path, 64, true);
    if (!text) return std::nullopt;
    double v = 0;
    const char* end = text->data() + text->size();
    const auto [ptr, ec] = std::from_chars(text->data(), end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
      Fail(path, "must be a number");
      return std::nullopt;
    }
    if (!(v >= lo && v <= hi)) {
      Fail(path, "must be " + range);
      return std::nullopt;
    }
    return v;
  }

  std::optional<double> ChildNumber(const xmlNode* parent, const std::string& path,
                                    std::string_view name, double lo, double hi,
                                    const std::string& range) {
    xmlNode* c = Need(parent, path, name);
    if (!c) return std::nullopt;
    return Number(c, path + "/" + std::string(name), lo, hi, range);
  }

  std::optional<std::string> ChildText(const xmlNode* parent, const std::string& path,
                                       std::string_view name, std::size_t max_bytes,
                                       bool required) {
    xmlNode* c = Need(parent, path, name, required);
    if (!c) return required ? std::nullopt : std::optional<std::string>("");
    return Text(c, path + "/" + std::string(name), max_bytes, required);
  }

 private:
  ValidationErrors* errors_;
  const OrderLimits& limits_;
  int count_ = 0;
};

// Parses the text into a tree, or reports why not: too large, not well-formed (syntax), a DTD,
// too deep. `root_path` gets "/" + the root element's name.
DocPtr ParseXml(std::string_view xml, const OrderLimits& limits, ValidationErrors* errors) {
  if (xml.size() > limits.max_xml_bytes) {
    errors->errors.push_back({"", "the XML document must be at most " +
                                      std::to_string(limits.max_xml_bytes) + " bytes"});
    return nullptr;
  }
  std::unique_ptr<xmlParserCtxt, void (*)(xmlParserCtxt*)> ctxt(xmlNewParserCtxt(),
                                                                xmlFreeParserCtxt);
  if (!ctxt) {
    errors->errors.push_back({"", "out of memory reading the XML document"});
    return nullptr;
  }
  // No network, no entity substitution (the default), no messages on stderr.
  const int options = XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING;
  DocPtr doc(xmlCtxtReadMemory(ctxt.get(), xml.data(), static_cast<int>(xml.size()), nullptr,
                               nullptr, options));
  if (!doc || !ctxt->wellFormed) {
    const xmlError* e = xmlCtxtGetLastError(ctxt.get());
    std::string message = e && e->message ? e->message : "not well-formed";
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
      message.pop_back();
    }
    errors->syntax = true;
    errors->errors.push_back({"", "not well-formed XML" +
                                      (e ? " (line " + std::to_string(e->line) + ")" : "") + ": " +
                                      Excerpt(message, 200)});
    return nullptr;
  }
  if (doc->intSubset || doc->extSubset) {
    errors->errors.push_back({"", "a DOCTYPE is not accepted"});
    return nullptr;
  }
  const xmlNode* root = xmlDocGetRootElement(doc.get());
  if (!root) {
    errors->syntax = true;
    errors->errors.push_back({"", "not well-formed XML: no root element"});
    return nullptr;
  }
  if (Depth(root, limits.max_depth) > limits.max_depth) {
    errors->errors.push_back(
        {"", "elements must nest at most " + std::to_string(limits.max_depth) + " levels"});
    return nullptr;
  }
  return doc;
}

std::string Indexed(const std::string& path, std::string_view name, std::size_t i) {
  return path + "/" + std::string(name) + "[" + std::to_string(i + 1) + "]";
}

const std::string kPositive = "> 0 and <= ";

}  // namespace

std::optional<json> VmacOrderToJson(std::string_view xml, ValidationErrors* errors,
                                    const OrderLimits& limits) {
  ValidationErrors local;
  ValidationErrors& errs = errors ? *errors : local;
  errs = {};
  DocPtr doc = ParseXml(xml, limits, &errs);
  if (!doc) return std::nullopt;
  XmlReader r(&errs, limits);
  const xmlNode* message = xmlDocGetRootElement(doc.get());
  if (Name(message) != "Message") {
    r.Fail("/" + std::string(Name(message)), "must be a Message element (a VMAC order.xml)");
    r.Finish();
    return std::nullopt;
  }
  const std::string root = "/Message";
  const double max_extent = limits.max_extent;
  const std::string extent_range = kPositive + FormatNumber(max_extent) + " mm";
  const std::string grams_range = ">= 0 grams";
  constexpr double kMaxGrams = 1e15;

  json doc_json = json::object();
  doc_json["units"] = "mm";
  // A palletizing order: `auto` runs the layered palletizer beside Jampack and EP-FFD and keeps
  // the fewest pallets, then the best score (the order format has no planner of its own).
  doc_json["planner"] = "auto";
  json bin = json::object();
  bin["kind"] = "pallet";

  // The pallet.
  std::string at = root + "/PalletInit";
  const xmlNode* pallet = nullptr;
  if (const xmlNode* init = r.Need(message, root, "PalletInit")) {
    if (const xmlNode* pallets = r.Need(init, at, "Pallets")) {
      at += "/Pallets";
      std::vector<xmlNode*> all = Children(pallets, "Pallet");
      if (all.empty()) r.Fail(at + "/Pallet", "is required");
      if (all.size() > 1) r.Fail(at, "must hold one Pallet (one pallet type per order)");
      if (all.size() == 1) pallet = all[0];
      at += "/Pallet";
    }
  }
  if (pallet) {
    if (const xmlNode* dims = r.Need(pallet, at, "Dimensions")) {
      const std::string d = at + "/Dimensions";
      auto length = r.ChildNumber(dims, d, "Length", 0, max_extent, extent_range);
      auto width = r.ChildNumber(dims, d, "Width", 0, max_extent, extent_range);
      auto height = r.ChildNumber(dims, d, "MaxLoadHeight", 0, max_extent, extent_range);
      auto grams = r.ChildNumber(dims, d, "MaxLoadWeight", 0, kMaxGrams, grams_range);
      if (length && width && height) {
        for (auto [v, name] :
             {std::pair{*length, "Length"}, {*width, "Width"}, {*height, "MaxLoadHeight"}}) {
          if (v <= 0) r.Fail(d + "/" + name, "must be " + extent_range);
        }
        bin["size"] = {JsonNumber(*length), JsonNumber(*width), JsonNumber(*height)};
      }
      if (grams) bin["max_weight"] = JsonNumber(*grams / 1000);
    }
    std::array<double, 2> overhang{0, 0};
    if (const xmlNode* over = r.Need(pallet, at, "Overhang", false)) {
      const std::string o = at + "/Overhang";
      const char* const names[2] = {"Length", "Width"};
      for (int a = 0; a < 2; ++a) {
        if (const xmlNode* v = r.Need(over, o, names[a], false)) {
          auto mm = r.Number(v, o + "/" + names[a], 0, max_extent,
                             ">= 0 and <= " + FormatNumber(max_extent) + " mm");
          if (mm) overhang[a] = *mm;
        }
      }
    }
    bin["overhang"] = {JsonNumber(overhang[0]), JsonNumber(overhang[1])};
  }
  doc_json["bin"] = std::move(bin);

  // The order lines.
  json items = json::array();
  const xmlNode* order = r.Need(message, root, "Order");
  at = root + "/Order";
  if (order) {
    if (const xmlNode* id = r.Need(order, at, "ID", false)) {
      if (auto s = r.Text(id, at + "/ID", limits.max_order_id_bytes, false)) {
        doc_json["order_id"] = *s;
      }
    }
    const xmlNode* lines = r.Need(order, at, "OrderLines");
    at += "/OrderLines";
    std::vector<xmlNode*> all = lines ? Children(lines, "OrderLine") : std::vector<xmlNode*>{};
    if (lines && all.empty()) r.Fail(at + "/OrderLine", "is required (at least one)");
    if (static_cast<std::int64_t>(all.size()) > limits.max_item_types) {
      r.Fail(at, "must hold at most " + std::to_string(limits.max_item_types) + " OrderLines");
      all.clear();
    }
    std::map<std::string, std::size_t> line_of_id;
    std::int64_t units = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const std::string line = Indexed(at, "OrderLine", i);
      json item = json::object();
      bool ok = true;
      auto keep = [&](bool present) { ok = ok && present; };
      if (const xmlNode* article = r.Need(all[i], line, "Article")) {
        const std::string a = line + "/Article";
        json art = json::object();
        auto id = r.ChildText(article, a, "ID", limits.max_sku_bytes, true);
        auto description =
            r.ChildText(article, a, "Description", limits.max_description_bytes, false);
        auto type = r.ChildText(article, a, "Type", limits.max_sku_bytes, false);
        auto family = r.ChildText(article, a, "Family", limits.max_sku_bytes, false);
        auto length = r.ChildNumber(article, a, "Length", 0, max_extent, extent_range);
        auto width = r.ChildNumber(article, a, "Width", 0, max_extent, extent_range);
        auto height = r.ChildNumber(article, a, "Height", 0, max_extent, extent_range);
        auto grams = r.ChildNumber(article, a, "Weight", 0, kMaxGrams, grams_range);
        keep(id && description && type && family && length && width && height && grams);
        if (length && width && height) {
          for (auto [v, name] :
               {std::pair{*length, "Length"}, {*width, "Width"}, {*height, "Height"}}) {
            if (v <= 0) {
              r.Fail(a + "/" + name, "must be " + extent_range);
              ok = false;
            }
          }
        }
        if (id) {
          auto [it, fresh] = line_of_id.emplace(*id, i);
          if (!fresh) {
            r.Fail(a + "/ID", "repeats the Article ID of " + Indexed(at, "OrderLine", it->second) +
                                  " (one OrderLine per article)");
            ok = false;
          }
        }
        if (ok) {
          item["sku"] = *id;
          item["size"] = {JsonNumber(*length), JsonNumber(*width), JsonNumber(*height)};
          item["weight"] = JsonNumber(*grams / 1000);
          item["rotation"] = "upright";
          art["id"] = *id;
          if (!description->empty()) art["description"] = *description;
          if (!type->empty()) art["type"] = *type;
          if (!family->empty()) art["family"] = *family;
          item["article"] = std::move(art);
        }
      } else {
        ok = false;
      }
      json barcodes = json::array();
      if (const xmlNode* codes = r.Need(all[i], line, "Barcodes")) {
        const std::string b = line + "/Barcodes";
        std::vector<xmlNode*> each = Children(codes, "Barcode");
        if (each.empty()) {
          r.Fail(b + "/Barcode", "is required (one per box)");
          ok = false;
        }
        if (units + static_cast<std::int64_t>(each.size()) > limits.max_units) {
          r.Fail(b, "the order must hold at most " + std::to_string(limits.max_units) +
                        " boxes (Barcodes) in all");
          each.clear();
          ok = false;
        }
        units += static_cast<std::int64_t>(each.size());
        for (std::size_t k = 0; k < each.size(); ++k) {
          auto code = r.Text(each[k], Indexed(b, "Barcode", k), limits.max_sku_bytes, true);
          keep(code.has_value());
          if (code) barcodes.push_back(*code);
        }
      } else {
        ok = false;
      }
      if (ok) {
        item["quantity"] = barcodes.size();
        item["barcodes"] = std::move(barcodes);
        items.push_back(std::move(item));
      }
    }
  }
  doc_json["items"] = std::move(items);
  if (r.failed()) {
    r.Finish();
    return std::nullopt;
  }
  return doc_json;
}

namespace {

// Orientation codes of the VMAC format: which article axis (length 0, width 1, height 2) lies
// along x, y, z. 1 and 2 are upright; the others lay the box on a side. The competition's
// scorer reads each code of a group alike.
struct OrientationCode {
  int code;
  std::array<int, 3> axes;
  std::array<int, 4> aliases;
};
constexpr std::array<OrientationCode, 6> kOrientations = {{
    {1, {0, 1, 2}, {1, 3, 13, 15}},
    {2, {1, 0, 2}, {2, 4, 14, 16}},
    {5, {0, 2, 1}, {5, 7, 17, 19}},
    {6, {2, 0, 1}, {6, 8, 18, 20}},
    {9, {2, 1, 0}, {9, 11, 21, 23}},
    {10, {1, 2, 0}, {10, 12, 22, 24}},
}};

std::string Integer(double v) { return std::to_string(std::llround(v)); }

xmlNode* AddText(xmlNode* parent, const char* name, const std::string& text) {
  return xmlNewTextChild(parent, nullptr, reinterpret_cast<const xmlChar*>(name),
                         reinterpret_cast<const xmlChar*>(text.c_str()));
}
xmlNode* AddElement(xmlNode* parent, const char* name) {
  return xmlNewChild(parent, nullptr, reinterpret_cast<const xmlChar*>(name), nullptr);
}
void AddPoint(xmlNode* parent, const char* name, double x, double y, double z) {
  xmlNode* p = AddElement(parent, name);
  AddText(p, "X", Integer(x));
  AddText(p, "Y", Integer(y));
  AddText(p, "Z", Integer(z));
}

// PlacePositions are whole millimetres, but a box of odd size at a whole-millimetre corner has
// its centre on a half millimetre: it must move half a millimetre one way or the other. Per
// horizontal axis, each such box moves down (-0.5) unless that would press it into a box it
// touches on its low side (or out past the allowed overhang), else up (+0.5); boxes are decided
// in order of their low faces, so every neighbour below is decided first and this is the least
// shift that keeps them apart. A box squeezed between two that cannot move (whole-millimetre
// centres, or the pallet's limits) has no such shift; `conflicts` counts those pairs.
std::vector<std::array<double, 2>> HalfMillimetreShifts(const Order& order, const PackedBin& bin,
                                                        std::int64_t* conflicts) {
  const std::vector<Placement>& boxes = bin.placements;
  const std::size_t n = boxes.size();
  const double tpm = TicksPerMm(order);
  const BinType& pallet = order.instance.bin();
  std::vector<std::array<double, 2>> shift(n, {0, 0});
  *conflicts = 0;
  for (int a = 0; a < 2; ++a) {
    const int other = 1 - a;
    auto lo = [&](std::size_t i) { return boxes[i].position[a]; };
    auto hi = [&](std::size_t i) { return boxes[i].position[a] + boxes[i].size[a]; };
    auto half = [&](std::size_t i) {
      const double centre = (lo(i) + boxes[i].size[a] / 2.0) / tpm;
      return std::fabs(centre - std::floor(centre) - 0.5) < 1e-9;
    };
    // Two boxes face each other across a gap when their other two extents overlap.
    auto facing = [&](std::size_t i, std::size_t j) {
      const Placement &p = boxes[i], &q = boxes[j];
      return p.position[other] < q.position[other] + q.size[other] &&
             q.position[other] < p.position[other] + p.size[other] &&
             p.position.z < q.position.z + q.size[2] && q.position.z < p.position.z + p.size[2];
    };
    std::vector<std::size_t> by_lo(n), by_hi(n);
    for (std::size_t i = 0; i < n; ++i) by_lo[i] = by_hi[i] = i;
    std::sort(by_lo.begin(), by_lo.end(),
              [&](std::size_t x, std::size_t y) { return lo(x) < lo(y); });
    std::sort(by_hi.begin(), by_hi.end(),
              [&](std::size_t x, std::size_t y) { return hi(x) < hi(y); });
    const double floor_mm = -pallet.overhang[a] / tpm;
    const double ceiling_mm = (pallet.size[a] + pallet.overhang[a]) / tpm;
    for (std::size_t i : by_lo) {
      if (!half(i)) continue;
      // Neighbours on the low side less than a millimetre away: shift(i) >= shift(j) - gap.
      bool down = lo(i) / tpm - 0.5 >= floor_mm - 1e-9;
      auto first = std::lower_bound(by_hi.begin(), by_hi.end(), lo(i) - tpm,
                                    [&](std::size_t j, double v) { return hi(j) <= v; });
      for (auto it = first; it != by_hi.end() && hi(*it) <= lo(i) && down; ++it) {
        const double gap = (lo(i) - hi(*it)) / tpm;
        if (*it != i && facing(i, *it) && -0.5 < shift[*it][a] - gap - 1e-9) down = false;
      }
      shift[i][a] = down ? -0.5 : 0.5;
      if (!down && hi(i) / tpm + 0.5 > ceiling_mm + 1e-9) ++*conflicts;
    }
    // What the greedy order could not avoid: a box pressed into the one above it.
    for (std::size_t i = 0; i < n; ++i) {
      auto first = std::lower_bound(by_hi.begin(), by_hi.end(), lo(i) - tpm,
                                    [&](std::size_t j, double v) { return hi(j) <= v; });
      for (auto it = first; it != by_hi.end() && hi(*it) <= lo(i); ++it) {
        const double gap = (lo(i) - hi(*it)) / tpm;
        if (*it != i && facing(i, *it) && shift[i][a] < shift[*it][a] - gap - 1e-9) ++*conflicts;
      }
    }
  }
  return shift;
}

// The given size of an item line in millimetres (from its ticks if the order was built without
// the sizes as given).
std::array<double, 3> SizeMm(const Order& order, int item) {
  std::array<double, 3> mm{};
  if (static_cast<std::size_t>(item) >= order.item_sizes.size()) {
    const double tpm = TicksPerMm(order);
    for (int a = 0; a < 3; ++a) mm[a] = order.instance.items()[item].size[a] / tpm;
    return mm;
  }
  const double mm_per_unit = order.ticks_per_unit / TicksPerMm(order);
  for (int a = 0; a < 3; ++a) mm[a] = order.item_sizes[item][a] * mm_per_unit;
  return mm;
}

// An item line's article and barcodes; none for orders built without them.
const ItemArticle* ArticleOf(const Order& order, int item) {
  const auto i = static_cast<std::size_t>(item);
  return i < order.item_articles.size() && order.item_articles[i] ? &*order.item_articles[i]
                                                                  : nullptr;
}
const std::vector<std::string>& BarcodesOf(const Order& order, int item) {
  static const std::vector<std::string> kNone;
  const auto i = static_cast<std::size_t>(item);
  return i < order.item_barcodes.size() ? order.item_barcodes[i] : kNone;
}

}  // namespace

std::string VmacPackList(const Order& order, const Solution& solution) {
  const Instance& in = order.instance;
  const BinType& bin = in.bin();
  const double tpm = TicksPerMm(order);
  DocPtr doc(xmlNewDoc(reinterpret_cast<const xmlChar*>("1.0")));
  xmlNode* response = xmlNewNode(nullptr, reinterpret_cast<const xmlChar*>("Response"));
  xmlDocSetRootElement(doc.get(), response);
  xmlNode* list = AddElement(response, "PackList");
  AddText(list, "OrderID", order.order_id.empty() ? "0" : order.order_id);
  xmlNode* pallets = AddElement(list, "PackPallets");
  for (std::size_t b = 0; b < solution.bins.size(); ++b) {
    xmlNode* pallet = AddElement(pallets, "PackPallet");
    AddText(pallet, "PalletNumber", std::to_string(b + 1));
    xmlNode* dims = AddElement(pallet, "Dimensions");
    AddText(dims, "Length", Integer(bin.size[0] / tpm));
    AddText(dims, "Width", Integer(bin.size[1] / tpm));
    AddText(dims, "MaxLoadHeight", Integer(bin.size[2] / tpm));
    AddText(dims, "MaxLoadWeight",
            std::isfinite(bin.max_weight) ? Integer(bin.max_weight * 1000) : "0");
    xmlNode* over = AddElement(pallet, "Overhang");
    AddText(over, "Length", Integer(bin.overhang[0] / tpm));
    AddText(over, "Width", Integer(bin.overhang[1] / tpm));
    xmlNode* packages = AddElement(pallet, "Packages");
    const std::vector<Placement>& placements = solution.bins[b].placements;
    std::int64_t conflicts = 0;
    const std::vector<std::array<double, 2>> shifts =
        HalfMillimetreShifts(order, solution.bins[b], &conflicts);
    if (conflicts > 0) {
      const std::string note = " whole-millimetre centres press " + std::to_string(conflicts) +
                               " pairs of boxes (or a box and the pallet's limit) half a"
                               " millimetre into each other ";
      xmlAddChild(pallet, xmlNewComment(reinterpret_cast<const xmlChar*>(note.c_str())));
    }
    std::vector<const Placement*> sorted;
    for (const Placement& p : placements) sorted.push_back(&p);
    std::stable_sort(sorted.begin(), sorted.end(), [](const Placement* x, const Placement* y) {
      return x->sequence < y->sequence;
    });
    for (std::size_t k = 0; k < sorted.size(); ++k) {
      const Placement& p = *sorted[k];
      const ItemType& item = in.items()[p.item];
      const ItemArticle* article = ArticleOf(order, p.item);
      const std::vector<std::string>& codes = BarcodesOf(order, p.item);
      xmlNode* package = AddElement(packages, "Package");
      AddText(package, "PackSequence", std::to_string(k + 1));
      xmlNode* art = AddElement(package, "Article");
      const std::array<double, 3> mm = SizeMm(order, p.item);
      AddText(art, "ID", article ? article->id : item.sku);
      AddText(art, "Description", article ? article->description : item.sku);
      AddText(art, "Type", article && !article->type.empty() ? article->type : "0");
      AddText(art, "Length", Integer(mm[0]));
      AddText(art, "Width", Integer(mm[1]));
      AddText(art, "Height", Integer(mm[2]));
      AddText(art, "Weight", Integer(item.weight * 1000));
      AddText(art, "Family", article && !article->family.empty() ? article->family : "0");
      const std::size_t unit = static_cast<std::size_t>(p.unit);
      AddText(package, "Barcode",
              unit < codes.size() ? codes[unit] : item.sku + "-" + std::to_string(unit + 1));
      // PlacePosition: the centre of the top face, in whole millimetres (see
      // HalfMillimetreShifts for centres on half millimetres).
      const std::array<double, 2>& moved = shifts[sorted[k] - placements.data()];
      const double x = std::round((p.position.x + p.size[0] / 2.0) / tpm + moved[0]);
      const double y = std::round((p.position.y + p.size[1] / 2.0) / tpm + moved[1]);
      const double z = static_cast<double>(p.position.z + p.size[2]) / tpm;
      AddPoint(package, "PlacePosition", x, y, z);
      int code = 1;
      for (const OrientationCode& o : kOrientations) {
        if (p.size[0] == item.size[o.axes[0]] && p.size[1] == item.size[o.axes[1]] &&
            p.size[2] == item.size[o.axes[2]]) {
          code = o.code;
          break;
        }
      }
      AddText(package, "Orientation", std::to_string(code));
      // No approach planning: zeros, as the competition's reference pack lists write them.
      for (const char* name : {"ApproachPoint1", "ApproachPoint2", "ApproachPoint3"}) {
        AddPoint(package, name, 0, 0, 0);
      }
    }
  }
  xmlChar* text = nullptr;
  int size = 0;
  xmlDocDumpFormatMemoryEnc(doc.get(), &text, &size, "UTF-8", 1);
  std::string out(reinterpret_cast<const char*>(text), static_cast<std::size_t>(size));
  xmlFree(text);
  return out;
}

namespace {

// The order on a grid twice as fine: a PlacePosition (whole millimetres) is the centre of a
// face, so corners fall on half millimetres.
std::optional<Order> HalfTickOrder(const Order& order) {
  const Instance& in = order.instance;
  BinType bin = in.bin();
  for (Length& v : bin.size) v *= 2;
  for (Length& v : bin.overhang) v *= 2;
  if (bin.cog_window) {
    CogWindow& w = *bin.cog_window;
    w.x_lo *= 2, w.x_hi *= 2, w.y_lo *= 2, w.y_hi *= 2;
  }
  PackingOptions options = in.options();
  options.stability.com_margin *= 2;
  InstanceBuilder builder;
  builder.SetBin(bin).SetOptions(options);
  for (ItemType item : in.items()) {
    for (Length& v : item.size) v *= 2;
    builder.AddItem(std::move(item));
  }
  Result<Instance> instance = std::move(builder).Build();
  if (!instance.ok()) return std::nullopt;
  Order out = order;
  out.instance = std::move(instance).value();
  out.ticks_per_unit *= 2;
  return out;
}

}  // namespace

std::optional<VmacPackListRead> ReadVmacPackList(const Order& order, std::string_view xml,
                                                 ValidationErrors* errors) {
  ValidationErrors local;
  ValidationErrors& errs = errors ? *errors : local;
  errs = {};
  const OrderLimits limits;
  DocPtr doc = ParseXml(xml, limits, &errs);
  if (!doc) return std::nullopt;
  XmlReader r(&errs, limits);
  std::optional<Order> fine = HalfTickOrder(order);
  if (!fine) {
    r.Fail("", "the order's sizes are too large to read a pack list against");
    r.Finish();
    return std::nullopt;
  }
  const xmlNode* top = xmlDocGetRootElement(doc.get());
  std::string at = "/" + std::string(Name(top));
  const xmlNode* list = Name(top) == "PackList" ? top : Child(top, "PackList");
  if (!list) {
    r.Fail(at + "/PackList", "is required (a VMAC packlist.xml)");
    r.Finish();
    return std::nullopt;
  }
  if (list != top) at += "/PackList";
  const xmlNode* pallets = r.Need(list, at, "PackPallets");
  at += "/PackPallets";
  std::vector<xmlNode*> all = pallets ? Children(pallets, "PackPallet") : std::vector<xmlNode*>{};
  if (pallets && all.empty()) r.Fail(at + "/PackPallet", "is required (at least one)");

  // Item lines by article ID (an XML order's article, else the sku).
  const Instance& in = fine->instance;
  std::map<std::string, std::vector<int>> lines_of_id;
  for (std::size_t i = 0; i < in.items().size(); ++i) {
    const ItemArticle* a = ArticleOf(order, static_cast<int>(i));
    lines_of_id[a ? a->id : in.items()[i].sku].push_back(static_cast<int>(i));
  }
  const double tpm = TicksPerMm(*fine);
  const std::string any_mm = "a number";
  constexpr double kMaxMm = 1e9;
  VmacPackListRead out;
  std::vector<std::int64_t> copies(in.items().size(), 0);
  std::int64_t packages_read = 0;
  for (std::size_t b = 0; b < all.size(); ++b) {
    const std::string pallet = Indexed(at, "PackPallet", b);
    PackedBin bin;
    std::int64_t unknown = 0;
    const xmlNode* packages = r.Need(all[b], pallet, "Packages");
    std::vector<xmlNode*> each = packages ? Children(packages, "Package") : std::vector<xmlNode*>{};
    packages_read += static_cast<std::int64_t>(each.size());
    if (packages_read > limits.max_units) {
      r.Fail(pallet + "/Packages",
             "a pack list must hold at most " + std::to_string(limits.max_units) + " packages");
      break;
    }
    for (std::size_t k = 0; k < each.size(); ++k) {
      const std::string pk = Indexed(pallet + "/Packages", "Package", k);
      const xmlNode* package = each[k];
      std::optional<double> sequence =
          r.ChildNumber(package, pk, "PackSequence", 1, 1e9, "an integer >= 1");
      int pack_sequence = 0;
      if (sequence && *sequence != std::floor(*sequence)) {
        r.Fail(pk + "/PackSequence", "must be an integer >= 1");
        sequence.reset();
      } else if (sequence) {
        pack_sequence = static_cast<int>(*sequence);
      }
      auto orientation = r.ChildNumber(package, pk, "Orientation", 1, 24, "an integer in 1..24");
      std::optional<double> place[3];
      if (const xmlNode* pos = r.Need(package, pk, "PlacePosition")) {
        const char* const names[3] = {"X", "Y", "Z"};
        for (int a = 0; a < 3; ++a) {
          place[a] = r.ChildNumber(pos, pk + "/PlacePosition", names[a], -kMaxMm, kMaxMm, any_mm);
        }
      }
      std::optional<std::string> id;
      std::optional<double> dims[3];
      if (const xmlNode* article = r.Need(package, pk, "Article")) {
        id = r.ChildText(article, pk + "/Article", "ID", limits.max_sku_bytes, true);
        const char* const names[3] = {"Length", "Width", "Height"};
        for (int a = 0; a < 3; ++a) {
          if (Child(article, names[a])) {
            dims[a] = r.ChildNumber(article, pk + "/Article", names[a], 0, kMaxMm, any_mm);
          }
        }
      }
      if (!sequence || !orientation || !place[0] || !place[1] || !place[2] || !id) continue;
      const OrientationCode* code = nullptr;
      for (const OrientationCode& o : kOrientations) {
        if (std::find(o.aliases.begin(), o.aliases.end(), static_cast<int>(*orientation)) !=
            o.aliases.end()) {
          code = &o;
        }
      }
      if (!code || *orientation != std::floor(*orientation)) {
        r.Fail(pk + "/Orientation", "must be an orientation code (1, 2, 5, 6, 9 or 10)");
        continue;
      }
      // The line with this article ID (and, when several share it, these dimensions).
      int item = -1;
      if (auto it = lines_of_id.find(*id); it != lines_of_id.end()) {
        for (int candidate : it->second) {
          const std::array<double, 3> mm = SizeMm(order, candidate);
          bool same = true;
          for (int a = 0; a < 3; ++a)
            same = same && (!dims[a] || std::fabs(*dims[a] - mm[a]) < 1e-6);
          if (same) {
            item = candidate;
            break;
          }
        }
      }
      if (item < 0) {
        ++unknown;
        continue;
      }
      // Positions are read as the competition's scorer reads them: whole millimetres,
      // truncated toward zero (its files state some as 124.5).
      Placement p;
      p.item = item;
      p.unit = copies[item]++;
      p.sequence = pack_sequence - 1;
      const Dims& size = in.items()[item].size;
      for (int a = 0; a < 3; ++a) p.size[a] = size[code->axes[a]];
      std::array<Length, 3> centre{};
      for (int a = 0; a < 3; ++a) centre[a] = std::llround(std::trunc(*place[a]) * tpm);
      p.position = {centre[0] - p.size[0] / 2, centre[1] - p.size[1] / 2, centre[2] - p.size[2]};
      bin.placements.push_back(p);
    }
    out.pallets.push_back(std::move(bin));
    out.unknown.push_back(unknown);
  }
  if (r.failed()) {
    r.Finish();
    return std::nullopt;
  }
  out.order = std::move(*fine);
  return out;
}

}  // namespace jp::api
