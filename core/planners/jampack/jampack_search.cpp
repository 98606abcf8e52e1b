#include "core/planners/jampack/jampack_search.h"

#include <algorithm>
#include <atomic>
#include <deque>
#include <functional>
#include <mutex>
#include <numeric>
#include <thread>

#include "core/parallel.h"
#include "core/planners/ep_ffd/ep_ffd_policy.h"
#include "core/planners/first_fit.h"
#include "core/planners/jampack/jampack_policy.h"
#include "core/planners/preferring_policy.h"
#include "core/search/brkga.h"
#include "core/stability/stability_model.h"

namespace jp {

namespace {

using Less = std::function<bool(const Dims&, const Dims&)>;

// The adjusted bin count (Gonçalves & Resende 2013): bins plus the least-filled bin's fill
// fraction, so among plans with as many bins the one whose weakest bin is emptiest (closest to
// one bin fewer) ranks first. Lower is better.
double AdjustedBins(const std::vector<PackedBin>& bins, const Dims& bin_size) {
  const double capacity = static_cast<double>(VolumeOf(bin_size));
  double least = bins.empty() ? 0 : 1;
  for (const PackedBin& b : bins) {
    least = std::min(least, static_cast<double>(PackedVolume(b)) / capacity);
  }
  return static_cast<double>(bins.size()) + least;
}

// Sort orders of Crainic et al. (2008) besides the paper's base-area/height order.
std::vector<Less> Portfolio(const Dims& bin) {
  const Area area_step = std::max<Area>(1, BaseArea(bin) / 10);
  const Length height_step = std::max<Length>(1, bin[2] / 10);
  return {
      [](const Dims& a, const Dims& b) {  // volume, then height
        if (VolumeOf(a) != VolumeOf(b)) return VolumeOf(a) > VolumeOf(b);
        return a[2] > b[2];
      },
      [area_step](const Dims& a, const Dims& b) {  // clustered area-height
        if (BaseArea(a) / area_step != BaseArea(b) / area_step) return BaseArea(a) > BaseArea(b);
        return a[2] > b[2];
      },
      [height_step](const Dims& a, const Dims& b) {  // clustered height-area
        if (a[2] / height_step != b[2] / height_step) return a[2] > b[2];
        return BaseArea(a) > BaseArea(b);
      },
      [](const Dims& a, const Dims& b) {  // longest edge, then volume
        Length ma = std::max({a[0], a[1], a[2]}), mb = std::max({b[0], b[1], b[2]});
        if (ma != mb) return ma > mb;
        return VolumeOf(a) > VolumeOf(b);
      },
  };
}

// EP-FFD's plan at the requested level, as the planner would make it, without reports to the
// caller's callbacks (a candidate here; `control` decides what is offered). It stops at
// `stop_at` (the search's wall stop or the run's time budget, whichever comes first: EP-FFD is
// quadratic, and a large order's pass could otherwise outlast the whole search budget), and the
// caller's progress callback is still asked, with the units the first plan placed, so that a
// cancel reaches it.
Result<std::vector<PackedBin>> EpFfdCandidate(const Instance& instance,
                                              const std::vector<Unit>& units,
                                              const StabilityContext& stability,
                                              const RunControl& control,
                                              std::chrono::steady_clock::time_point stop_at) {
  Params own = control.params();
  const auto& progress = control.params().progress;
  const auto placed = static_cast<std::int64_t>(units.size());
  own.progress = {};
  if (progress) {
    own.progress = [&progress, placed](std::int64_t, std::int64_t) {
      return progress(placed, placed);
    };
  }
  own.new_solution = {};
  own.max_candidates = 0;
  stop_at = std::min(stop_at, control.deadline());
  if (stop_at != std::chrono::steady_clock::time_point::max()) {
    own.time_budget = std::max(std::chrono::milliseconds(1),
                               std::chrono::duration_cast<std::chrono::milliseconds>(
                                   stop_at - std::chrono::steady_clock::now()));
  }
  RunControl quiet(own, placed);
  return PackEpFfd(instance, units, stability, quiet, own.ep_ffd);
}

// The GA's population for an order of `units` units and a budget of `decodes` candidates: about
// twenty generations of the budget, between 20 and 100 chromosomes.
int PopulationFor(std::size_t units, int decodes) {
  const int by_budget = decodes / 20;
  const int by_size =
      static_cast<int>(std::min<std::size_t>(100, std::max<std::size_t>(20, units)));
  return std::clamp(by_budget, 20, by_size);
}

struct DecodedPlan {
  std::vector<PackedBin> bins;
};

}  // namespace

Result<std::vector<PackedBin>> JampackPassPreferring(const Instance& instance,
                                                     const std::vector<Unit>& order,
                                                     const std::vector<int>& orientation_first,
                                                     const StabilityContext& stability,
                                                     const PlacementPredicate* accept,
                                                     RunControl* control) {
  const JampackPolicy policy(instance.bin(), instance.options().min_support, &stability,
                             instance.options().buffer, accept);
  if (std::none_of(orientation_first.begin(), orientation_first.end(),
                   [](int k) { return k > 0; })) {
    return FirstFitPass(instance, order, policy, control);
  }
  return FirstFitPass(instance, order,
                      PreferringPolicy<JampackPolicy>(policy, instance, orientation_first),
                      control);
}

Result<std::vector<PackedBin>> SearchJampackOrders(
    const Instance& instance, std::vector<Unit> first, std::vector<PackedBin> best,
    const SearchBudget& budget, const StabilityContext& stability, RunControl& control) {
  const std::int64_t total = static_cast<std::int64_t>(first.size());
  const int n = static_cast<int>(first.size());
  const Dims& bin_size = instance.bin().size;
  Volume volume = 0;
  for (const Unit& u : first) volume += VolumeOf(instance.items()[u.item].size);
  const std::size_t lower_bound = static_cast<std::size_t>(VolumeLowerBound(volume, bin_size));
  const PlacementPredicate* accept = &control.params().accept_placement;
  double best_fit = AdjustedBins(best, bin_size);
  // The search's wall stop counts from here and bounds EP-FFD's candidate too.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point stop_at =
      budget.wall.count() > 0 ? Clock::now() + budget.wall : Clock::time_point::max();

  if (budget.with_ep_ffd && best.size() > lower_bound) {
    Status s = control.Poll(total);
    if (!s.ok() && s.code() != StatusCode::kDeadlineExceeded) return s;
    if (s.ok() && control.TakeCandidate()) {
      Result<std::vector<PackedBin>> ep =
          EpFfdCandidate(instance, first, stability, control, stop_at);
      // Out of time is no plan from EP-FFD; a cancel is the caller's and ends the run.
      if (!ep.ok() && ep.status().code() == StatusCode::kCancelled) return ep.status();
      if (ep.ok() && AdjustedBins(*ep, bin_size) < best_fit) {
        best = std::move(ep).value();
        best_fit = AdjustedBins(best, bin_size);
        control.Offer(best);
      }
    }
  }
  if (budget.decodes <= 0 || n == 0 || best.size() <= lower_bound) return best;

  // At kEquilibrium the GA screens at StabilityContext::Screening (kCom, or the tipping bound
  // under a lateral load); its last improvements are decoded at the requested level at the end.
  const bool screening = stability.level() == StabilityLevel::kEquilibrium;
  const StabilityContext pass_level = screening ? stability.Screening() : stability;

  // Orientation keys only where some item may turn.
  std::vector<int> orientations(instance.items().size(), 1);
  bool turns = false;
  for (std::size_t i = 0; i < orientations.size(); ++i) {
    const ItemType& item = instance.items()[i];
    orientations[i] = static_cast<int>(AllowedOrientations(item).size());
    turns = turns || orientations[i] > 1;
  }
  const int keys = n + (turns ? static_cast<int>(orientations.size()) : 0);
  struct Genes {
    std::vector<Unit> order;
    std::vector<int> orientation_first;
  };
  auto genes_of = [&](const search::RandomKeys& k) {
    Genes g;
    g.order.reserve(first.size());
    for (int index : search::OrderOfKeys(k, n)) g.order.push_back(first[index]);
    KeepPickClassOrder(instance, g.order);
    if (turns) {
      g.orientation_first.resize(orientations.size());
      for (std::size_t i = 0; i < orientations.size(); ++i) {
        g.orientation_first[i] = std::min(
            orientations[i] - 1, static_cast<int>(k[n + i] * static_cast<double>(orientations[i])));
      }
    }
    return g;
  };

  std::mutex failure_mutex;
  Status failure = Status::Ok();
  // What a decode stops at, and how it hears of a cancel: only the calling thread may ask the
  // caller's progress callback (it need not be thread-safe); the others see `cancelled`.
  const Clock::time_point decode_stop = std::min(stop_at, control.deadline());
  const std::thread::id caller_thread = std::this_thread::get_id();
  const auto& caller_progress = control.params().progress;
  std::atomic<bool> cancelled{false};
  search::Brkga<DecodedPlan> ga(
      keys, {.population = PopulationFor(first.size(), budget.decodes), .seed = budget.seed},
      [&](const search::RandomKeys& k) {
        const Genes g = genes_of(k);
        // A decode of a shuffled order can take far longer than the sorted first pass: it ticks
        // against the search's stop and the caller's cancel, and one cut short is no plan.
        Params decode_params;
        decode_params.progress = [&](std::int64_t, std::int64_t) {
          if (std::this_thread::get_id() == caller_thread && caller_progress &&
              !caller_progress(total, total)) {
            cancelled = true;
          }
          return !cancelled.load();
        };
        if (decode_stop != Clock::time_point::max()) {
          decode_params.time_budget = std::max(
              std::chrono::milliseconds(1),
              std::chrono::duration_cast<std::chrono::milliseconds>(decode_stop - Clock::now()));
        }
        RunControl decode_control(decode_params, total);
        Result<std::vector<PackedBin>> bins = JampackPassPreferring(
            instance, g.order, g.orientation_first, pass_level, accept, &decode_control);
        if (!bins.ok() && (bins.status().code() == StatusCode::kDeadlineExceeded ||
                           bins.status().code() == StatusCode::kCancelled)) {
          return search::Decoded<DecodedPlan>{};
        }
        if (!bins.ok()) {
          const std::lock_guard<std::mutex> lock(failure_mutex);
          if (failure.ok()) failure = bins.status();
          return search::Decoded<DecodedPlan>{};
        }
        const double fit = AdjustedBins(*bins, bin_size);
        return search::Decoded<DecodedPlan>{fit, {std::move(bins).value()}};
      });

  // The first generation: the paper's order (the pass over `first`), then the portfolio's.
  std::vector<search::RandomKeys> seeds;
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  seeds.push_back(search::KeysOfOrder(identity, keys));
  for (const Less& less : Portfolio(bin_size)) {
    std::vector<int> order = identity;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return less(instance.items()[first[a].item].size, instance.items()[first[b].item].size);
    });
    std::vector<int> position_of(n);
    for (int p = 0; p < n; ++p) position_of[order[p]] = p;
    seeds.push_back(search::KeysOfOrder(position_of, keys));
  }

  // The wall stop also refuses a chunk of decodes (one per thread) that would likely end past
  // it: one pass of a very large order may take longer than the whole budget.
  Clock::time_point chunk_started = Clock::now();
  Clock::duration chunk_time = budget.first_pass;
  std::size_t best_bins = best.size();
  int taken = 0;
  Status stopped = Status::Ok();
  std::deque<search::RandomKeys> finalists;  // the last improvements, newest last
  const double first_fit = best_fit;
  ThreadTeam team(control.threads());
  ga.Run(
      seeds, team, control.threads(),
      [&] {
        if (taken >= budget.decodes || best_bins <= lower_bound || cancelled) return false;
        {
          const std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure.ok()) return false;
        }
        if (stop_at != Clock::time_point::max()) {
          const Clock::time_point now = Clock::now();
          if (now - chunk_started > std::chrono::microseconds(200)) {  // a new chunk
            chunk_time = now - chunk_started;
            chunk_started = now;
          }
          if (now + chunk_time >= stop_at) return false;
        }
        if (!control.TakeCandidate()) return false;
        Status s = control.Poll(total);
        if (!s.ok()) {
          if (s.code() != StatusCode::kDeadlineExceeded) stopped = s;
          return false;
        }
        ++taken;
        return true;
      },
      [&](const search::BrkgaBest<DecodedPlan>& found) {
        if (!found.plan) return;
        if (screening) {  // screened plans are estimates: compared with the checked first plan
          if (!(found.fitness < first_fit)) return;
          best_bins = std::min(best_bins, found.plan->bins.size());
          finalists.push_back(found.keys);
          if (static_cast<int>(finalists.size()) > kEquilibriumFinalists) finalists.pop_front();
          return;
        }
        if (!(found.fitness < best_fit)) return;
        best_bins = std::min(best_bins, found.plan->bins.size());
        best_fit = found.fitness;
        best = found.plan->bins;
        control.Offer(best);
      });
  if (cancelled) return Status::Cancelled("cancelled by caller");
  if (!stopped.ok()) return stopped;
  if (!failure.ok()) return failure;
  if (!screening) return best;

  // The best plan at the requested level: the finalists, best (newest) first.
  for (auto f = finalists.rbegin(); f != finalists.rend(); ++f) {
    Status s = control.Poll(total);
    if (s.code() == StatusCode::kDeadlineExceeded) break;  // the best checked plan stands
    if (!s.ok()) return s;
    control.CountCandidate();
    const Genes g = genes_of(*f);
    Result<std::vector<PackedBin>> bins =
        JampackPassPreferring(instance, g.order, g.orientation_first, stability, accept);
    if (!bins.ok()) return bins.status();
    const double fit = AdjustedBins(*bins, bin_size);
    if (fit < best_fit) {
      best_fit = fit;
      best = std::move(bins).value();
      control.Offer(best);
    }
  }
  return best;
}

}  // namespace jp
