#include "core/optimize.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include "core/check/sequence.h"
#include "core/planners/heightmap/shaped.h"
#include "core/planners/max_volume/max_volume.h"
#include "core/planners/planner.h"
#include "core/planners/registry.h"
#include "core/run_control.h"
#include "core/shape/voxelize.h"
#include "core/space/support.h"
#include "core/stability/cog_window.h"
#include "core/stability/stability_model.h"

namespace jp {

namespace {

// With a planning buffer the unit's reservation (ReservedSize) must fit.
bool FitsEmptyBin(const ItemType& item, const Dims& bin, double buffer) {
  for (const Dims& given : AllowedOrientations(item)) {
    const Dims d = buffer > 0 ? ReservedSize(given, buffer) : given;
    if (d[0] <= bin[0] && d[1] <= bin[1] && d[2] <= bin[2]) return true;
  }
  return false;
}

// Why a unit cannot stand alone on the floor of an empty bin in any allowed rotation, or ""
// when it can (strict mode only: then its own rules may forbid every placement).
// Alone in an empty bin only the item's rotations and size matter (equilibrium is linear in the
// mass), so answers are kept per (size, rotation, allowed_vertical) for orders with many lines.
using AloneMemo = std::map<std::tuple<Dims, Rotation, VerticalAxes>, std::string>;
std::string UnstableAlone(const StabilityContext& stability, int item, AloneMemo& memo) {
  if (!stability.strict()) return "";
  const ItemType& it = stability.instance().items()[item];
  const auto key = std::make_tuple(it.size, it.rotation, it.allowed_vertical);
  if (auto known = memo.find(key); known != memo.end()) return known->second;
  const Dims& bin = stability.instance().bin().size;
  auto admitted = [&](const StabilityContext& at) {
    const BinStability empty(&at);
    for (const Dims& d : AllowedOrientations(it)) {
      if (d[0] <= bin[0] && d[1] <= bin[1] && d[2] <= bin[2] &&
          empty.Admits(BoxAt({0, 0, 0}, d), item)) {
        return true;
      }
    }
    return false;
  };
  // Under gravity alone a box whose whole base is on the floor balances (its weight acts inside
  // its base, as com asks): no LP is needed then.
  const StabilityLevel level = stability.level() == StabilityLevel::kEquilibrium &&
                                       stability.instance().options().stability.lateral_g == 0
                                   ? StabilityLevel::kCom
                                   : stability.level();
  std::string why;
  if (!admitted(stability.WithLevel(level))) {
    if (!admitted(stability.WithLevel(StabilityLevel::kSupport))) {
      why = "cannot stand alone on the floor of an empty bin under its own stability rules";
    } else if (!admitted(stability.WithLevel(StabilityLevel::kCom))) {
      why = "base too small for com_margin in every allowed rotation";
    } else {
      why = "not in equilibrium alone on the floor of an empty bin (friction, lateral_g)";
    }
  }
  memo.emplace(key, why);
  return why;
}

// A planner's bins as a plan: placements in a buildable sequence, fitted to the CoG window,
// support and load path figures from final geometry. In strict mode the planner's placement
// order is the sequence: every step of it passed the stability filter.
Result<Solution> Finish(Solution solution, std::vector<PackedBin> bins,
                        const StabilityContext& stability) {
  solution.bins = std::move(bins);
  if (HasShapes(stability.instance().items())) {
    // Voxel plans (core/planners/heightmap/shaped.h): the placement order is the sequence, the
    // planner's support is final (nothing is built under a placed unit), and the cog is the
    // mass-weighted mean of the units' voxel centroids. The box load path does not apply.
    const Instance& in = stability.instance();
    const std::vector<std::shared_ptr<const Shape>> shapes = OrderShapes(in);
    for (PackedBin& bin : solution.bins) {
      double mass = 0;
      std::array<double, 3> moment{0, 0, 0};
      for (int k = 0; k < static_cast<int>(bin.placements.size()); ++k) {
        Placement& p = bin.placements[k];
        p.sequence = k;
        const std::array<double, 3> c = VoxelCentroid(shapes[p.item]->poses[p.pose]);
        const double m = stability.mass(p.item), e = static_cast<double>(shapes[p.item]->voxel);
        for (int a = 0; a < 3; ++a)
          moment[a] += m * (static_cast<double>(p.position[a]) + c[a] * e);
        mass += m;
      }
      for (int a = 0; a < 3; ++a) bin.cog[a] = mass > 0 ? moment[a] / mass : 0;
    }
    std::erase_if(solution.bins, [](const PackedBin& b) { return b.placements.empty(); });
    return solution;
  }
  std::map<int, std::int64_t> removed_for_cog;  // item -> units
  for (PackedBin& bin : solution.bins) {
    if (stability.strict()) {
      for (int k = 0; k < static_cast<int>(bin.placements.size()); ++k) {
        bin.placements[k].sequence = k;
      }
    } else {
      std::vector<int> order = PlacementOrder(bin.placements);
      std::vector<Placement> sorted;
      sorted.reserve(order.size());
      for (int k = 0; k < static_cast<int>(order.size()); ++k) {
        sorted.push_back(bin.placements[order[k]]);
        sorted.back().sequence = k;
      }
      bin.placements = std::move(sorted);
    }
    // Units placed later may fill in under an overhang.
    SetFinalSupport(bin.placements, DeckOf(stability.instance().bin()));
    // A later unit never supports an earlier one (top-down sequence), so mirroring or cutting
    // the sequence's tail keeps every remaining unit's support.
    for (const Placement& p : FitCogWindow(stability.instance(), stability.masses(), bin).removed) {
      removed_for_cog[p.item] += 1;
    }
    SetLoadPathFigures(stability.instance(), stability.masses(), bin);
    solution.top_down_buildable = solution.top_down_buildable && IsTopDownBuildable(bin.placements);
  }
  std::erase_if(solution.bins, [](const PackedBin& b) { return b.placements.empty(); });
  for (const auto& [item, quantity] : removed_for_cog) {
    solution.unpacked.push_back(
        {item, quantity, "would put the bin's centre of gravity outside cog_window"});
  }
  solution.stability_stats = stability.stats();
  if (!solution.top_down_buildable) {
    // Never emit an unbuildable sequence silently: PlacementOrder and the strict filter's prism
    // rule guarantee buildability, so reaching this is a bug in the core, reported as such.
    return Status::Internal(
        "placement planner produced a sequence that is not buildable from above");
  }
  return solution;
}

}  // namespace

QualityBudget BudgetOf(Quality quality) {
  // Calibrated on the reference machine (docs/benchmarks.md, "Quality levels").
  switch (quality) {
    case Quality::kFast: return {25'000, std::chrono::milliseconds(50)};
    case Quality::kBalanced: return {1'200'000, std::chrono::milliseconds(1'000)};
    case Quality::kBest: return {12'000'000, std::chrono::milliseconds(10'000)};
  }
  return {0, std::chrono::milliseconds(0)};
}

PlanObjective ObjectiveOf(const std::vector<PackedBin>& bins) {
  PlanObjective out;
  out.bins = bins.size();
  for (std::size_t b = 0; b + 1 < bins.size(); ++b) out.volume_but_last += PackedVolume(bins[b]);
  out.volume = out.volume_but_last + (bins.empty() ? 0 : PackedVolume(bins.back()));
  return out;
}

// Orders with shapes: only the heightmap planner plans voxels, and not every rule is offered.
Status ShapedOrderSupported(const Instance& instance, const Params& params) {
  if (params.planner != Planner::kHeightmap) {
    return Status::InvalidArgument(
        "items with a shape are planned by the heightmap planner only (\"planner\": "
        "\"heightmap\")");
  }
  if (instance.options().stability.level == StabilityLevel::kEquilibrium) {
    return Status::InvalidArgument(
        "stability level equilibrium is not offered for items with a shape (voxel contacts are "
        "not planar faces); use support or com");
  }
  if (instance.options().buffer > 0) {
    return Status::InvalidArgument(
        "option buffer is not offered for items with a shape yet (voxel plans reserve none)");
  }
  if (!NewShapedBin(instance.bin().size, OrderVoxel(instance))) {
    return Status::InvalidArgument("the voxel edge gives the bin more than " +
                                   std::to_string(kMaxHeightmapCells) + " cells a side");
  }
  if (instance.bin().is_pallet()) {
    return Status::InvalidArgument("items with a shape need a bin without overhang");
  }
  if (instance.bin().cog_window) {
    return Status::InvalidArgument("cog_window is not offered for items with a shape");
  }
  for (const ItemType& item : instance.items()) {
    if (!item.stackable || std::isfinite(item.max_load) || item.pick_class != 0) {
      return Status::InvalidArgument(
          "max_load, stackable and pick_class are not offered in orders with shaped items");
    }
  }
  return Status::Ok();
}

bool ConsultsPlacementPredicate(Planner planner) {
  return planner == Planner::kJampack || planner == Planner::kEpFfd || planner == Planner::kAuto;
}
bool SupportsMaxVolume(Planner planner) {
  return planner == Planner::kJampack || planner == Planner::kEpFfd;
}

namespace {

// A buffer or a placement predicate the chosen planner would ignore is refused, never dropped.
Status BufferAndPredicateSupported(const Instance& instance, const Params& params) {
  const std::string planner = std::string(EntryOf(params.planner).name);
  if (instance.options().buffer > 0 && instance.bin().cog_window) {
    return Status::InvalidArgument("option buffer is not offered with a cog_window yet");
  }
  if (params.accept_placement) {
    if (!ConsultsPlacementPredicate(params.planner)) {
      return Status::InvalidArgument(
          "a placement predicate (a cell's reach) is not consulted by "
          "the " +
          planner + " planner yet; use jampack, ep-ffd or auto");
    }
    if (instance.bin().cog_window) {
      return Status::InvalidArgument("a placement predicate is not offered with a cog_window yet");
    }
  }
  return Status::Ok();
}

// Units the planner left out: no spot the placement predicate accepts, or (max_volume) no room
// in the one bin.
void ReportRejectedUnits(const Instance& instance, const Params& params, Solution& solution) {
  const std::string& reason = params.objective == Objective::kMaxVolume
                                  ? std::string(kLeftOutOfOneBin)
                                  : params.placement_rejected_reason;
  std::vector<std::int64_t> accounted(instance.items().size(), 0);
  for (const PackedBin& bin : solution.bins) {
    for (const Placement& p : bin.placements) ++accounted[p.item];
  }
  for (const Unpacked& u : solution.unpacked) accounted[u.item] += u.quantity;
  for (std::size_t i = 0; i < accounted.size(); ++i) {
    const std::int64_t missing = instance.items()[i].quantity - accounted[i];
    if (missing > 0) {
      solution.unpacked.push_back({static_cast<int>(i), missing, reason});
    }
  }
}

}  // namespace

Result<Solution> Optimize(const Instance& instance, const Params& params) {
  if (HasShapes(instance.items())) {
    if (Status s = ShapedOrderSupported(instance, params); !s.ok()) return s;
  }
  if (Status s = BufferAndPredicateSupported(instance, params); !s.ok()) return s;
  const bool max_volume = params.objective == Objective::kMaxVolume;
  if (max_volume && !SupportsMaxVolume(params.planner)) {
    return Status::InvalidArgument(
        "objective max_volume is offered by the jampack and ep-ffd "
        "planners only, not by " +
        std::string(EntryOf(params.planner).name));
  }
  const bool shaped = HasShapes(instance.items());
  Solution solution;
  const StabilityContext stability(instance);
  AloneMemo alone;
  std::vector<Unit> units;
  Volume packable_volume = 0;
  const auto& items = instance.items();
  for (int i = 0; i < static_cast<int>(items.size()); ++i) {
    const ItemType& it = items[i];
    if (shaped) {
      if (it.weight > instance.bin().max_weight) {
        solution.unpacked.push_back({i, it.quantity, "heavier than the bin's max_weight"});
      } else if (std::string why = ShapedUnplaceableAlone(instance, i); !why.empty()) {
        solution.unpacked.push_back({i, it.quantity, std::move(why)});
      } else {
        for (std::int64_t u = 0; u < it.quantity; ++u) units.push_back({i, u});
        packable_volume += ShapedVolume(instance, i) * it.quantity;
      }
      continue;
    }
    if (!FitsEmptyBin(it, instance.bin().size, instance.options().buffer)) {
      solution.unpacked.push_back(
          {i, it.quantity,
           FitsEmptyBin(it, instance.bin().size, 0)
               ? "larger than the bin in every allowed rotation with the order's buffer"
               : "larger than the bin in every allowed rotation"});
      continue;
    }
    if (it.weight > instance.bin().max_weight) {
      solution.unpacked.push_back({i, it.quantity, "heavier than the bin's max_weight"});
      continue;
    }
    if (std::string why = UnstableAlone(stability, i, alone); !why.empty()) {
      solution.unpacked.push_back({i, it.quantity, std::move(why)});
      continue;
    }
    for (std::int64_t u = 0; u < it.quantity; ++u) units.push_back({i, u});
    packable_volume += VolumeOf(it.size) * it.quantity;
  }
  solution.volume_lower_bound = VolumeLowerBound(packable_volume, instance.bin().size);

  const bool may_leave_units = params.accept_placement || max_volume;
  RunControl control(
      params, static_cast<std::int64_t>(units.size()),
      [&solution, &stability, &instance, &params, may_leave_units](std::vector<PackedBin> bins) {
        Result<Solution> done = Finish(solution, std::move(bins), stability);
        if (done.ok() && may_leave_units) ReportRejectedUnits(instance, params, *done);
        return done;
      });
  Result<std::vector<PackedBin>> bins =
      max_volume ? PackMaxVolume(instance, units, stability, control, params)
                 : EntryOf(params.planner).plan(instance, units, stability, control, params);
  if (!bins.ok()) return bins.status();
  solution.variant = control.variant();
  solution.decision_stats = control.decision_stats();
  Result<Solution> finished = Finish(std::move(solution), std::move(bins).value(), stability);
  if (finished.ok() && may_leave_units) ReportRejectedUnits(instance, params, *finished);
  return finished;
}

}  // namespace jp
