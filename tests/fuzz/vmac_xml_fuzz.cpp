// libFuzzer target: the VMAC XML readers (libxml2). Every input goes through both: an order.xml
// (POST /v1/orders with Content-Type application/xml) through VmacOrderToJson and, when that
// gives a document, ParseOrder, as the orders handler does; and a packlist.xml (`jampacker
// score`) through ReadVmacPackList against a fixed order (tests/data/vmac/Challenge2.order.xml).
// Invariant: a refused document names a reason.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "api/vmac_xml.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

const jp::api::Order& FixedOrder() {
  static const jp::api::Order order = [] {
    jp::api::ValidationErrors errors;
    std::optional<nlohmann::json> doc = jp::api::VmacOrderToJson(
        jp::fuzz::ReadSourceFile("tests/data/vmac/Challenge2.order.xml"), &errors);
    if (!doc) jp::fuzz::Fail("fixture order.xml refused", errors.Summary());
    std::optional<jp::api::Order> parsed = jp::api::ParseOrder(*doc, &errors);
    if (!parsed) jp::fuzz::Fail("fixture order refused", errors.Summary());
    return *std::move(parsed);
  }();
  return order;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  jp::api::ValidationErrors errors;
  std::optional<nlohmann::json> doc = jp::api::VmacOrderToJson(xml, &errors);
  if (!doc && errors.errors.empty()) jp::fuzz::Fail("order.xml refused without a reason");
  // The orders handler stores (and later re-parses) the document as text.
  if (doc) {
    const std::string text = doc->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    std::optional<jp::api::Order> order = jp::api::ParseOrder(text, &errors);
    if (!order && errors.errors.empty()) jp::fuzz::Fail("order refused without a reason");
  }
  if (!jp::api::ReadVmacPackList(FixedOrder(), xml, &errors) && errors.errors.empty()) {
    jp::fuzz::Fail("packlist.xml refused without a reason");
  }
  return 0;
}
