// Static equilibrium of a stack of boxes under gravity (and optional lateral inertial loads),
// with Coulomb friction, as an LP (core/stability/lp.h): thesis Eq. 2-4 generalised to the whole
// stack with full 3-D force and torque balance and action-reaction between touching boxes.
//
// Formulation (docs/stability.md): every contact (box on box, box on floor; box against box or
// wall side by side) is an integer rectangle; the contact force is a set of forces at its
// corners. At a horizontal contact each corner force lies in the friction cone linearised as a
// pyramid with kFrictionFacets generators (inner approximation: conservative); side contacts
// carry normal force only (no friction, so no prestress can hold a box up). Each box balances
// its weight m g (-z) plus, per load case, lateral_g m g along +x, -x, +y or -y.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/model/instance.h"
#include "core/model/solution.h"

namespace jp {

inline constexpr int kFrictionFacets = 8;

struct StackBody {
  Box box;
  double mass = 0;  // kg, > 0
};

struct EquilibriumSettings {
  double friction = 0.5;
  double lateral_g = 0;  // 0: gravity only (one LP); > 0: four load cases
  bool walls = false;    // the bin's side walls carry normal force
  Dims bin{};            // for the walls
  // StackEquilibrium only: no LP, Admits applies the tipping bound alone (a necessary condition:
  // it admits more than the LPs would), for screening a search's orders cheaply.
  bool bound_only = false;
  // A pallet's deck (DeckOf): the floor pushes only on the part of a base over it; nullopt: the
  // whole base.
  std::optional<Box> deck;
  // >= 0: a contact where a box rests on another box carries force only on its rectangle inset
  // by this fraction of the upper box's height on every side (to its centre line along an axis
  // narrower than twice that); the floor's and side contacts are whole. A restriction: a stack
  // that balances with it balances without it. The planners keep lateral_margin / 2 here, a
  // reserve for a dynamic shake beyond lateral_g (StabilityOptions::lateral_margin).
  double support_inset_per_height = 0;
};

// Whether the whole stack is in equilibrium under every load case. `stats` (may be null)
// counts the LPs solved and their time.
bool StackInEquilibrium(const std::vector<StackBody>& bodies, const EquilibriumSettings& settings,
                        StabilityStats* stats);

// The same question asked once per placement as a bin is built: Admits(candidate) asks it for
// the stack plus the candidate; Add(body) commits the last admitted body. May solve only the part
// of the stack the candidate loads, holding the rest at its last solution, and falls back to the
// whole stack before it says no, so its answer is the whole stack's.
class StackEquilibrium {
 public:
  explicit StackEquilibrium(EquilibriumSettings settings);
  ~StackEquilibrium();
  StackEquilibrium(StackEquilibrium&&) noexcept;
  StackEquilibrium& operator=(StackEquilibrium&&) noexcept;
  StackEquilibrium(const StackEquilibrium&);
  StackEquilibrium& operator=(const StackEquilibrium&);

  bool Admits(const StackBody& candidate, StabilityStats* stats) const;
  void Add(const StackBody& body);

 private:
  struct State;
  bool Decide(const StackBody& candidate, StabilityStats* stats) const;  // Admits, unmemoised
  std::unique_ptr<State> state_;
};

}  // namespace jp
