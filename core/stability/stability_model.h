// The candidate filter every planner applies, beyond min_support (which the planners' free-space
// code checks): one BinStability per open bin says whether a candidate placement keeps every rule
// the order asks for, for the stack as it stands after that placement.
//
// In strict mode (Instance::strict_stability) the filter also asks that nothing placed so far
// lies in the vertical prism above the candidate, so the planner's placement order is itself a
// top-down sequence; Optimize then keeps that order as the plan's `sequence`, and every step of it
// has been checked. Rules: pick_class (no earlier unit of this bin two or more classes above the
// candidate's), stackable (no support is unstackable), max_load (no unit's load path load over
// its max_load), kCom (every unit's load-path margin >= com_margin), kEquilibrium (the stack
// passes StackEquilibrium).
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "core/model/instance.h"
#include "core/model/solution.h"

namespace jp {

// Per Optimize call: the order's options and masses, and the LP counters (shared by threads).
class StabilityContext {
 public:
  explicit StabilityContext(const Instance& instance);

  const Instance& instance() const { return *instance_; }
  bool strict() const { return instance_->strict_stability(); }
  // The index of `item` in instance().items(), which the filter reads items by (online planners
  // get items by reference): 0 when not strict (never read), -1 if it is not one of them.
  int ItemIndex(const ItemType& item) const {
    if (!strict()) return 0;
    const std::vector<ItemType>& items = instance_->items();
    if (items.empty() || &item < items.data() || &item >= items.data() + items.size()) return -1;
    return static_cast<int>(&item - items.data());
  }
  double mass(int item) const { return masses_[item]; }
  const std::vector<double>& masses() const { return masses_; }
  // The level the filter applies: the order's, or lower while a search screens orders
  // cheaply before decoding its best ones at the order's level (jampack_search).
  StabilityLevel level() const { return level_; }
  StabilityContext WithLevel(StabilityLevel level) const;
  // The level a search screens orders at before decoding its best at the order's: kCom, or
  // under a lateral load kEquilibrium with the tipping bound alone (no LP, StackEquilibrium's
  // `bound_only`): the com level never sees a lateral load, so its best orders were seldom
  // the best at lateral_g > 0.
  StabilityContext Screening() const;
  bool bound_only() const { return bound_only_; }
  // Some item has a finite max_load: loads must be tracked even below kCom.
  bool load_limits() const { return load_limits_; }

  void Count(const StabilityStats& delta) const;
  StabilityStats stats() const;

 private:
  const Instance* instance_;
  std::vector<double> masses_;
  StabilityLevel level_;
  bool bound_only_ = false;
  bool load_limits_ = false;
  struct Counters {
    std::atomic<std::int64_t> lp_solves{0};
    std::atomic<std::int64_t> lp_nanoseconds{0};
  };
  std::shared_ptr<Counters> counters_;
};

// One open bin. Cheap when the instance is not strict: Admits is then always true and Add keeps
// nothing.
class BinStability {
 public:
  explicit BinStability(const StabilityContext* context);
  ~BinStability();
  BinStability(BinStability&&) noexcept;
  BinStability& operator=(BinStability&&) noexcept;
  BinStability(const BinStability&);
  BinStability& operator=(const BinStability&);

  // `box` is collision-free and supported at least min_support; `item` indexes the instance.
  bool Admits(const Box& box, int item) const;
  void Add(const Box& box, int item);  // a box Admits accepted, before any other Add

 private:
  struct State;
  const StabilityContext* context_;
  std::unique_ptr<State> state_;
};

// Fills each placement's load and com_margin and the bin's cog from its final geometry
// (EvaluateLoadPath, CentreOfGravity), for every plan at every level.
void SetLoadPathFigures(const Instance& instance, const std::vector<double>& masses,
                        PackedBin& bin);

}  // namespace jp
