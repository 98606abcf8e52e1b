// libFuzzer target: an order document (POST /v1/orders, `jampacker pack`) through ParseOrder
// with the service's default limits: JSON syntax and nesting, every field's validation, item
// shapes (primitives, and base64 STL/OBJ/PLY meshes with their inside tests). Invariant: a
// refused order names at least one reason.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "api/order_json.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  jp::api::ValidationErrors errors;
  std::optional<jp::api::Order> order = jp::api::ParseOrder(text, &errors);
  if (!order && errors.errors.empty()) jp::fuzz::Fail("order refused without a reason");
  if (order && !errors.errors.empty())
    jp::fuzz::Fail("order accepted with errors", errors.Summary());
  return 0;
}
