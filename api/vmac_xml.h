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

// True if the text's first non-blank character (after a UTF-8 byte order mark) is '<' (content
// detection for the CLI).
bool LooksLikeXml(std::string_view text);

// order.xml -> the JSON order document. Errors name the element by an XPath-like pointer
// ("/Message/Order/OrderLines/OrderLine[3]/Article/Length"); syntax = true when the text is not
// well-formed XML. Bounded like JSON orders (limits: max_xml_bytes, max_depth, max_item_types
// OrderLines, max_units Barcodes, string bytes as the JSON fields they become); a DOCTYPE is
// refused. One Pallet per order; SecurityMargins, Restrictions and descriptions other than the
// articles' are not used.
std::optional<nlohmann::json> VmacOrderToJson(std::string_view xml, ValidationErrors* errors,
                                              const OrderLimits& limits = {});

// The pack list of a plan: one PackPallet per bin, PlacePosition = centre of the top face,
// Orientation codes, PackSequence consecutive from 1 per pallet, integers (mm).
std::string VmacPackList(const Order& order, const Solution& solution);

// packlist.xml -> the pallets it lists, as placements of `order`'s items, for scoring another
// tool's pack list. A package's article is matched by ID (an item line's article id, else its
// sku) and, when several lines share the ID, by its dimensions. Packages whose article is not
// in the order are counted in `unknown` per pallet (the scorer's "unordered article" errors;
// ScorePackList's `foreign`) rather than failing; copies beyond a line's quantity are placed
// (units >= quantity), so the scorer counts them as errors with their geometry. Positions are
// read as the competition's scorer reads them: truncated to whole millimetres. PlacePosition is
// the centre of a face, so corners fall on half millimetres: the placements are in the ticks of
// `order` (the input order on a grid twice as fine), not of the order passed in.
struct VmacPackListRead {
  std::vector<PackedBin> pallets;
  std::vector<std::int64_t> unknown;  // per pallet
  Order order;                        // the placements' instance and grid
};
std::optional<VmacPackListRead> ReadVmacPackList(const Order& order, std::string_view xml,
                                                 ValidationErrors* errors);

}  // namespace jp::api
