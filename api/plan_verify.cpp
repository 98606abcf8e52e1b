#include "api/plan_verify.h"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace jp::api {

CheckTolerances PlanTolerances(const Order& order) {
  constexpr double kSlack = 1 + 1e-9;  // the float arithmetic of printing and reading back
  CheckTolerances t;
  // One figure for com_margin (mm steps) and cog (tick steps): the larger half step.
  t.length_ticks =
      std::max(kPlanCogStepTicks, kPlanComMarginStepMm * TicksPerMm(order)) / 2 * kSlack + 1e-6;
  t.mass_kg = kPlanLoadStepKg / 2 * kSlack + 1e-9;
  return t;
}

PlanVerification VerifyPlan(const Order& order, const nlohmann::json& plan) {
  PlanVerification out;
  out.solution = ParsePlan(order, plan, &out.errors);
  if (out.solution) out.report = CheckPlan(order.instance, *out.solution, PlanTolerances(order));
  return out;
}

}  // namespace jp::api
