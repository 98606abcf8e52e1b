#include "core/planners/registry.h"

#include <array>

#include "core/planners/planner.h"
#include "core/planners/quasi_online/quasi_online.h"

namespace jp {

namespace {

// Hands a planner its own member of Params, so each entry function sees only its parameters.
template <auto Member, auto Function>
Result<std::vector<PackedBin>> WithOwnParams(const Instance& instance,
                                             const std::vector<Unit>& units,
                                             const StabilityContext& stability, RunControl& control,
                                             const Params& params) {
  return Function(instance, units, stability, control, params.*Member);
}

const std::array<PlannerEntry, 6> kPlanners = {{
    {Planner::kJampack, "jampack", "jampack", &WithOwnParams<&Params::jampack, &PackJampack>, true,
     &MakeJampackOnline},
    {Planner::kEpFfd, "ep-ffd", "ep_ffd", &WithOwnParams<&Params::ep_ffd, &PackEpFfd>, true,
     &MakeEpFfdOnline},
    {Planner::kLayered, "layered", "layered", &WithOwnParams<&Params::layered, &PackLayered>, true,
     nullptr, true},
    // Not in `auto`: it packs fewer units per bin than Jampack (docs/benchmarks.md, issue 10).
    {Planner::kHeightmap, "heightmap", "heightmap",
     &WithOwnParams<&Params::heightmap, &PackHeightmap>, false, &MakeHeightmapOnline},
    // Not in `auto`: units arrive in the order's order, it cannot reorder them. Its online form
    // needs the order's items (MakeQuasiOnline), so it has no bin-and-options factory.
    {Planner::kQuasiOnline, "quasi-online", "quasi_online", &PackQuasiOnline, false, nullptr},
    {Planner::kAuto, "auto", "", &PackAuto, false, nullptr},
}};

}  // namespace

std::span<const PlannerEntry> PlannerRegistry() { return kPlanners; }

const PlannerEntry& EntryOf(Planner planner) {
  for (const PlannerEntry& e : kPlanners) {
    if (e.planner == planner) return e;
  }
  return kPlanners.front();  // unreachable: every enum value has a row (registry_test)
}

const PlannerEntry* FindPlanner(std::string_view name) {
  for (const PlannerEntry& e : kPlanners) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::string PlannerNames(std::string_view separator) {
  std::string out;
  for (const PlannerEntry& e : kPlanners) {
    if (!out.empty()) out += separator;
    out += e.name;
  }
  return out;
}

}  // namespace jp
