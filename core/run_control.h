// Time budget, work budget, cancellation and best-so-far reports for a planner run, polled
// between placements and between candidate plans.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/optimize.h"

namespace jp {

class RunControl {
 public:
  // Turns a planner's bins into the plan `new_solution` receives (Optimize's finishing step).
  using Finisher = std::function<Result<Solution>(std::vector<PackedBin>)>;

  RunControl(const Params& params, std::int64_t total_units, Finisher finish = {});
  // Call after each placed unit; non-OK means stop now (cancelled or out of time).
  Status Tick(std::int64_t placed);
  // Like Tick, but always asks the progress callback (for loops whose steps are slow, such as
  // whole planner passes in a search).
  Status Poll(std::int64_t placed);

  // A further planner pass starts over from unit 0 (auto): report its progress, and so ask the
  // callback whether to cancel, again from the start.
  void RestartProgress() { next_report_ = 0; }

  // Work budget (Params::max_candidates). A planner's first pass is counted, never refused;
  // every further candidate plan asks first.
  void CountCandidate() { ++candidates_; }
  bool TakeCandidate();

  // A complete plan; passed to `new_solution` if strictly better by PlanObjective than every
  // plan passed before. Call on the thread that called Optimize.
  void Offer(const std::vector<PackedBin>& bins);

  // The variant a planner that tries several chose (Solution::variant); the last call stands.
  void SetVariant(std::string variant) { variant_ = std::move(variant); }
  const std::string& variant() const { return variant_; }
  // An item-at-a-time planner's decision figures (Solution::decision_stats).
  void SetDecisionStats(const DecisionStats& stats) { decision_stats_ = stats; }
  const DecisionStats& decision_stats() const { return decision_stats_; }

  // When the time budget runs out (time_point::max() without one), for planners that check it
  // on their own threads.
  std::chrono::steady_clock::time_point deadline() const {
    return has_deadline_ ? deadline_ : std::chrono::steady_clock::time_point::max();
  }

  const Params& params() const { return params_; }
  int threads() const { return params_.threads < 1 ? 1 : params_.threads; }

 private:
  const Params& params_;
  std::int64_t total_;
  std::chrono::steady_clock::time_point deadline_;
  bool has_deadline_;
  std::int64_t next_report_ = 0;
  std::int64_t candidates_ = 0;
  Finisher finish_;
  std::optional<PlanObjective> offered_;
  std::string variant_;
  DecisionStats decision_stats_;
};

}  // namespace jp
