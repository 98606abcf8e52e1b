// Jampack (Agarwal et al., Algorithm 1): first fit over open bins (core/planners/first_fit.h)
// with the ICP policy (jampack_policy.h), then the order search (jampack_search.h).
#include "core/planners/first_fit.h"
#include "core/planners/jampack/jampack_policy.h"
#include "core/planners/jampack/jampack_search.h"
#include "core/planners/planner.h"

namespace jp {

Result<std::vector<PackedBin>> JampackPass(const Instance& instance, const std::vector<Unit>& units,
                                           const StabilityContext& stability, RunControl* control,
                                           const PlacementPredicate* accept) {
  const JampackPolicy policy(instance.bin(), instance.options().min_support, &stability,
                             instance.options().buffer, accept);
  return FirstFitPass(instance, units, policy, control);
}

Result<std::vector<PackedBin>> PackJampack(const Instance& instance, const std::vector<Unit>& given,
                                           const StabilityContext& stability, RunControl& control,
                                           const JampackParams& params) {
  std::vector<Unit> units = given;
  if (instance.options().sort_items) SortByBaseAreaThenHeight(instance, units);
  control.CountCandidate();
  Result<std::vector<PackedBin>> first =
      JampackPass(instance, units, stability, &control, &control.params().accept_placement);
  if (!first.ok()) return first;
  control.Offer(*first);
  if (!instance.options().sort_items) return first;  // keep_order: the given order only
  int search_orders = params.search_orders;
  if (search_orders < 0) search_orders = AutoSearchOrders(static_cast<std::int64_t>(units.size()));
  if (search_orders == 0) return first;
  return SearchJampackOrders(instance, std::move(units), std::move(first).value(), search_orders,
                             params.seed, stability, control);
}

}  // namespace jp
