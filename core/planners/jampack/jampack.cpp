// Jampack (Agarwal et al., Algorithm 1): first fit over open bins (core/planners/first_fit.h)
// with the ICP policy (jampack_policy.h), then the order search (jampack_search.h).
#include <chrono>
#include <limits>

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
  const auto pass_started = std::chrono::steady_clock::now();
  Result<std::vector<PackedBin>> first =
      JampackPass(instance, units, stability, &control, &control.params().accept_placement);
  if (!first.ok()) return first;
  control.Offer(*first);
  // keep_order: the given order only, no GA; EP-FFD keeps that order too, so its plan may still
  // compete (whenever the budget would allow a search).
  const bool timed = params.search_time.count() > 0;
  const bool automatic = params.search_orders < 0 && !timed;
  const int affordable =
      timed       ? std::numeric_limits<int>::max()
      : automatic ? AutoSearchOrders(static_cast<std::int64_t>(units.size()), params.quality)
                  : params.search_orders;
  const int decodes = instance.options().sort_items ? affordable : 0;
  const bool with_ep_ffd =
      timed || (params.search_orders != 0 && (affordable > 0 || params.quality != Quality::kFast));
  if (decodes == 0 && !with_ep_ffd) return first;
  const SearchBudget budget{.decodes = decodes,
                            .with_ep_ffd = with_ep_ffd,
                            .wall = timed       ? params.search_time
                                    : automatic ? BudgetOf(params.quality).wall
                                                : std::chrono::milliseconds(0),
                            .seed = params.seed,
                            .first_pass = std::chrono::steady_clock::now() - pass_started};
  return SearchJampackOrders(instance, std::move(units), std::move(first).value(), budget,
                             stability, control);
}

}  // namespace jp
