// Planner::kLayered: the layered palletizer of Demisse et al. (VMAC 2012, Section III). Every
// variant (variants.h) is a complete plan (pallet_stack.h, or Jampack on the whole order); they
// run in parallel on Params::threads, in batches, within the time and work budget, and the best
// by PlanRank (fewest pallets, then the mean VMAC score) wins; ties go to the earlier variant.
//
// At `equilibrium` the variants are screened at `com` (an equilibrium LP per candidate placement
// is costly) and the best kEquilibriumFinalists are built again at the order's level, as
// Jampack's search does; only those are offered and returned.
#include <algorithm>
#include <chrono>
#include <optional>
#include <string>

#include "core/parallel.h"
#include "core/planners/layered/layer.h"
#include "core/planners/layered/pallet_stack.h"
#include "core/planners/layered/variants.h"
#include "core/planners/planner.h"
#include "core/stability/stability_model.h"

namespace jp {

namespace {

using layered::Deadline;
using layered::PlanRank;
using layered::Variant;

constexpr int kEquilibriumFinalists = 3;

struct Built {
  std::vector<PackedBin> pallets;
  PlanRank rank;
};

std::optional<Built> Build(const Instance& instance, const std::vector<Unit>& units,
                           const std::vector<layered::Article>& articles,
                           const StabilityContext& stability, const Variant& variant,
                           const LayeredParams& params, const Params& all_params,
                           Deadline deadline) {
  std::optional<std::vector<PackedBin>> pallets;
  if (variant.whole_order_jampack) {
    // Jampack's own search on one thread, within what is left of the budget.
    Params own;
    own.threads = 1;
    if (deadline != Deadline::max()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      own.time_budget = left;
    }
    RunControl control(own, static_cast<std::int64_t>(units.size()));
    Result<std::vector<PackedBin>> bins =
        PackJampack(instance, units, stability, control, all_params.jampack);
    if (!bins.ok()) return std::nullopt;
    pallets = std::move(bins).value();
  } else {
    pallets = layered::StackPallets(stability, articles, variant, params, deadline);
  }
  if (!pallets) return std::nullopt;
  Built out;
  out.rank = layered::RankPlan(instance, *pallets);
  out.pallets = std::move(*pallets);
  return out;
}

}  // namespace

Result<std::vector<PackedBin>> PackLayered(const Instance& instance, const std::vector<Unit>& units,
                                           const StabilityContext& stability, RunControl& control,
                                           const LayeredParams& params) {
  const Params& all = control.params();
  const Deadline deadline = control.deadline();
  const auto now = std::chrono::steady_clock::now();
  const std::vector<layered::Article> articles = layered::MakeArticles(instance, units);
  const BinType& bin = instance.bin();
  const std::vector<Variant> variants = layered::EnumerateVariants(
      params, bin.is_pallet() && (bin.overhang[0] > 0 || bin.overhang[1] > 0));
  const bool screen = stability.strict() && stability.level() == StabilityLevel::kEquilibrium;
  const StabilityContext screening = screen ? stability.WithLevel(StabilityLevel::kCom) : stability;
  const std::int64_t total = static_cast<std::int64_t>(units.size());
  // Screening leaves 40 % of what is left of the budget to the finalists.
  const Deadline screen_deadline = screen && deadline != Deadline::max() && deadline > now
                                       ? now + (deadline - now) * 6 / 10
                                       : deadline;

  std::vector<std::optional<Built>> built(variants.size());
  std::optional<std::size_t> best;
  auto better = [&](std::size_t k) {
    return built[k] && (!best || built[k]->rank.BetterThan(built[*best]->rank));
  };
  const int threads = control.threads();
  const std::size_t batch = static_cast<std::size_t>(2 * threads);
  bool out_of_time = false;
  for (std::size_t start = 0; start < variants.size() && !out_of_time;) {
    std::size_t count = std::min(batch, variants.size() - start);
    for (std::size_t k = 0; k < count; ++k) {
      if (start + k == 0) {
        control.CountCandidate();  // the first variant is the first pass: always built
      } else if (!control.TakeCandidate()) {
        count = k;
        out_of_time = true;  // the work budget is spent
        break;
      }
    }
    ParallelFor(threads, static_cast<int>(count), [&](int k) {
      built[start + k] = Build(instance, units, articles, screening, variants[start + k], params,
                               all, screen_deadline);
    });
    for (std::size_t k = start; k < start + count; ++k) {
      if (!better(k)) continue;
      best = k;
      if (!screen) control.Offer(built[k]->pallets);
    }
    start += count;
    if (Status s = control.Poll(total); !s.ok()) {
      if (s.code() != StatusCode::kDeadlineExceeded || !best) return s;
      out_of_time = true;
    }
    if (std::chrono::steady_clock::now() > screen_deadline && best) out_of_time = true;
  }
  if (!best) {
    return Status::DeadlineExceeded("time budget of " + std::to_string(all.time_budget.count()) +
                                    " ms exhausted before a layered plan was complete");
  }

  if (screen) {
    // The best screened variants, built again at the order's own level.
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < built.size(); ++k) {
      if (built[k]) order.push_back(k);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return built[a]->rank.BetterThan(built[b]->rank);
    });
    order.resize(std::min<std::size_t>(order.size(), kEquilibriumFinalists));
    std::vector<std::optional<Built>> final_built(order.size());
    ParallelFor(threads, static_cast<int>(order.size()), [&](int k) {
      final_built[k] =
          Build(instance, units, articles, stability, variants[order[k]], params, all, deadline);
    });
    std::optional<std::size_t> winner;
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (!final_built[k]) continue;
      if (!winner || final_built[k]->rank.BetterThan(final_built[*winner]->rank)) winner = k;
    }
    if (!winner) {
      return Status::DeadlineExceeded(
          "time budget of " + std::to_string(all.time_budget.count()) +
          " ms exhausted before a layered plan was complete at equilibrium");
    }
    control.Offer(final_built[*winner]->pallets);
    control.SetVariant(variants[order[*winner]].Name());
    return std::move(final_built[*winner]->pallets);
  }
  control.SetVariant(variants[*best].Name());
  return std::move(built[*best]->pallets);
}

}  // namespace jp
