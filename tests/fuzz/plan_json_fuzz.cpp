// libFuzzer target: a plan document (`jampacker check`; every plan the service writes is read
// back the same way) judged against a fixed order (examples/carton-mixed.json): JSON text with
// the nesting bound `check` uses, then VerifyPlan (ParsePlan's structure and tick-grid checks,
// then the independent checker). Invariant: a plan that cannot be read says why.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/json_text.h"
#include "api/order_json.h"
#include "api/plan_verify.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

const jp::api::Order& FixedOrder() {
  static const jp::api::Order order = [] {
    jp::api::ValidationErrors errors;
    std::optional<jp::api::Order> parsed =
        jp::api::ParseOrder(jp::fuzz::ReadSourceFile("examples/carton-mixed.json"), &errors);
    if (!parsed) jp::fuzz::Fail("fixture order refused", errors.Summary());
    return *std::move(parsed);
  }();
  return order;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const jp::api::Order& order = FixedOrder();
  jp::api::ValidationErrors errors;
  std::optional<nlohmann::json> plan =
      jp::api::ParseJsonText(text, jp::api::OrderLimits{}.max_depth, &errors);
  if (!plan) return 0;
  jp::api::PlanVerification verdict = jp::api::VerifyPlan(order, *plan);
  if (!verdict.solution && verdict.errors.errors.empty()) {
    jp::fuzz::Fail("plan unreadable without a reason");
  }
  return 0;
}
