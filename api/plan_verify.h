// A plan document judged against its order: read back with ParsePlan, then the independent
// checker. The one definition of "this plan text is valid", for `jampacker pack` (which refuses
// to write a plan that fails it) and `jampacker check`.
#pragma once

#include <optional>

#include <nlohmann/json_fwd.hpp>

#include "api/order_json.h"
#include "core/check/checker.h"

namespace jp::api {

struct PlanVerification {
  std::optional<Solution> solution;  // nullopt: the document cannot be read (see errors)
  ValidationErrors errors;
  CheckReport report;  // the checker's verdict on `solution`, when it was read
  bool valid() const { return solution.has_value() && report.ok(); }
};

// What a plan's rounding of its stability figures (order_json.h kPlan*Step*) can account for,
// in the checker's units: half a step, plus float noise.
CheckTolerances PlanTolerances(const Order& order);

// Reads the plan and runs CheckPlan on it with PlanTolerances(order).
PlanVerification VerifyPlan(const Order& order, const nlohmann::json& plan);

}  // namespace jp::api
