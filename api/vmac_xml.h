// The VMAC palletizing competition's XML formats (../shared/data/vmac/README.md): order.xml in,
// packlist.xml out and in. XML is parsed with libxml2; the canonical form of an order stays the
// JSON document of the README's contract: an order.xml becomes that document (units mm, a
// pallet bin, upright articles, grams -> kg, each article's fields and barcodes kept on its item
// line), so storage, validation and planning have one path, and a stored XML order can still be
// written back as a pack list.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "api/order_json.h"
#include "core/model/solution.h"

namespace jp::api {

// True if the text's first non-blank character is '<' (content detection for the CLI).
bool LooksLikeXml(std::string_view text);

// order.xml -> the JSON order document. Errors name the element by an XPath-like pointer
// ("/Message/Order/OrderLines/OrderLine[3]/Article/Length"); syntax = true when the text is not
// well-formed XML. Bounded like JSON orders (limits: size, counts, string lengths, depth).
std::optional<nlohmann::json> VmacOrderToJson(std::string_view xml, ValidationErrors* errors,
                                              const OrderLimits& limits = {});

// The pack list of a plan: one PackPallet per bin, PlacePosition = centre of the top face,
// Orientation codes, PackSequence consecutive from 1 per pallet, integers (mm).
std::string VmacPackList(const Order& order, const Solution& solution);

// packlist.xml -> the pallets it lists, as placements of `order`'s items, for scoring another
// tool's pack list. Packages whose article is not in the order, or beyond its quantity, are
// counted in `unknown` per pallet (the scorer's "unordered article" errors) rather than failing.
struct VmacPackListRead {
  std::vector<PackedBin> pallets;
  std::vector<std::int64_t> unknown;  // per pallet
};
std::optional<VmacPackListRead> ReadVmacPackList(const Order& order, std::string_view xml,
                                                 ValidationErrors* errors);

}  // namespace jp::api
