#include "api/plan_verify.h"

#include <nlohmann/json.hpp>

namespace jp::api {

PlanVerification VerifyPlan(const Order& order, const nlohmann::json& plan) {
  PlanVerification out;
  out.solution = ParsePlan(order, plan, &out.errors);
  if (out.solution) out.report = CheckPlan(order.instance, *out.solution);
  return out;
}

}  // namespace jp::api
