// The item-at-a-time form of a planner, beside Optimize: for planners that see units one at a
// time (a robot cell's conveyor; the quasi-online planner). The caller owns the sequence:
//
//   if (auto p = planner.Propose(item, lookahead, still_to_come)) planner.Commit(item, *p);
//   else { planner.OpenBin(); /* Propose again; nullopt now: it fits no empty bin */ }
//
// The state is the open bins, each with its free space and contents (core/space/).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "core/model/instance.h"
#include "core/optimize.h"
#include "core/space/bin_contents.h"
#include "core/space/free_space.h"
#include "core/stability/stability_model.h"

namespace jp {

struct OnlinePlacement {
  int bin = 0;  // as returned by OpenBin
  Point at;
  Dims size{};  // extents as placed
  double support = 1.0;
};

class OnlinePlanner {
 public:
  virtual ~OnlinePlanner() = default;

  // Opens an empty bin and returns its id (0, 1, ... in opening order).
  virtual int OpenBin() = 0;
  // Where `item` (one unit) would go in the open bins, or nullopt: it fits none of them.
  // `lookahead` are the next units already known, in arrival order; `still_to_come` the
  // catalogue of item types not yet arrived (quantities are upper bounds). Proposing changes
  // nothing; a first-fit policy may ignore both lists.
  virtual std::optional<OnlinePlacement> Propose(const ItemType& item,
                                                 std::span<const ItemType> lookahead,
                                                 std::span<const ItemType> still_to_come) const = 0;
  // Places `item` as proposed (a placement from Propose since the last change of state).
  virtual void Commit(const ItemType& item, const OnlinePlacement& placement) = 0;
  // Takes no more units into `bin`; its contents stay readable.
  virtual void CloseBin(int bin) = 0;

  // Open bins' ids, in opening order.
  virtual std::vector<int> OpenBins() const = 0;
  virtual const BinContents& Contents(int bin) const = 0;
  // The bin's free space as maximal empty boxes; null for a policy that keeps other free
  // space (EP-FFD keeps extreme points).
  virtual const FreeSpace* Space(int bin) const = 0;
};

// Jampack's corner-point policy and EP-FFD's extreme points, first fit over open bins; these
// check min_support only.
std::unique_ptr<OnlinePlanner> MakeJampackOnline(const BinType& bin, const PackingOptions& options);
std::unique_ptr<OnlinePlanner> MakeEpFfdOnline(const BinType& bin, const PackingOptions& options);
// The same for an order's stability rules as well (the bin and options of the context's
// instance; every proposal passes its filter, core/stability/stability_model.h). The items given
// to Propose and Commit must then be elements of that instance's items() (the filter reads the
// item's rules and mass by index); Propose returns nullopt for any other. The context must
// outlive the planner.
std::unique_ptr<OnlinePlanner> MakeJampackOnline(const StabilityContext& stability);
std::unique_ptr<OnlinePlanner> MakeEpFfdOnline(const StabilityContext& stability);
// Heightmap minimization (core/planners/heightmap/): the best of the open bins' placements by
// Eq. 3-7, Algorithm 6's orientation sets in turn; the quasi-online policy's oracle. Items as
// for the stability forms above when a context is given.
std::unique_ptr<OnlinePlanner> MakeHeightmapOnline(const BinType& bin,
                                                   const PackingOptions& options);
std::unique_ptr<OnlinePlanner> MakeHeightmapOnline(const StabilityContext& stability,
                                                   const HeightmapParams& params);

}  // namespace jp
