// The table of planners: name, enum, entry function, parameter struct. Everything that names a
// planner (order JSON, CLI, plans, tests) reads it from here. Adding a planner means adding its
// enum value (core/optimize.h), its parameter struct as a member of Params, its files under
// core/planners/<name>/, and one row in registry.cpp.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/optimize.h"
#include "core/planners/online.h"

namespace jp {

class RunControl;
class StabilityContext;
struct Unit;

using PlanFunction = Result<std::vector<PackedBin>> (*)(const Instance&, const std::vector<Unit>&,
                                                        const StabilityContext&, RunControl&,
                                                        const Params&);
using OnlineFactory = std::unique_ptr<OnlinePlanner> (*)(const BinType&, const PackingOptions&);

struct PlannerEntry {
  Planner planner;
  std::string_view name;    // as in orders, on the command line and in plans
  std::string_view params;  // the member of Params that holds its parameters ("" if none)
  PlanFunction plan;
  bool joins_auto;            // an offline multi-bin planner that Planner::kAuto runs
  OnlineFactory online;       // its item-at-a-time form, or null
  bool pallets_only = false;  // `auto` runs it only for pallets (BinType::is_pallet)
};

// In the order `auto` runs them (and names are listed in).
std::span<const PlannerEntry> PlannerRegistry();
const PlannerEntry& EntryOf(Planner planner);
const PlannerEntry* FindPlanner(std::string_view name);  // exact, case-sensitive
// Every name, in registry order, joined by `separator` ("jampack, ep-ffd, auto").
std::string PlannerNames(std::string_view separator = ", ");

}  // namespace jp
