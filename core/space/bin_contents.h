// What the planners know about one open bin's placed items: boxes, weight, and the queries both
// planners need (support of a candidate base, collision). The checker has its own code for these.
// With a planning buffer (PackingOptions::buffer) each box also owns a reservation, larger in x
// and y: collisions are between reservations, support and weight come from the real boxes.
#pragma once

#include <optional>
#include <unordered_map>
#include <vector>

#include "core/model/geometry.h"

namespace jp {

class BinContents {
 public:
  BinContents() = default;
  // `deck`: the floor's part that carries weight (DeckOf); nullopt: the floor is under every base.
  explicit BinContents(std::optional<Box> deck) : deck_(deck) {}

  void Add(const Box& box, double weight) { Add(box, weight, box); }
  // `reservation` contains `box` (ReservationOf).
  void Add(const Box& box, double weight, const Box& reservation);

  // Fraction of real `candidate`'s base that rests on the floor or on the real tops of placed
  // items (never on reservations: a margin carries nothing).
  double SupportFraction(const Box& candidate) const;
  // The part of `region`'s base (its footprint at region.lo.z) resting on the floor or on real
  // tops: its area (SupportFraction's numerator) and the xy bounding rectangle of that part
  // (`bounds`, z unused; empty when the area is 0). A box whose footprint lies inside `region`'s
  // at the same height is supported at most min(area, its overlap with bounds), so a planner
  // can reject candidates without the exact query (JampackPolicy).
  struct Carried {
    Area area = 0;
    Box bounds{};
  };
  Carried CarriedPart(const Box& region) const;
  // True if `candidate_reservation` overlaps a placed item's reservation.
  bool Collides(const Box& candidate_reservation) const;

  const std::vector<Box>& boxes() const { return boxes_; }  // real boxes
  const std::vector<Box>& reservations() const { return reserved_ ? reservations_ : boxes_; }
  double weight() const { return weight_; }

 private:
  const std::vector<int>* TopsAt(Length z) const;  // boxes ending at z; null: none

  std::vector<Box> boxes_;
  // reservations_[i] contains boxes_[i]; kept only once a reservation differs from its box
  // (reserved_), so that bins without a buffer cost what they did before (heightmap states are
  // copied).
  std::vector<Box> reservations_;
  bool reserved_ = false;
  std::unordered_map<Length, std::vector<int>> by_top_;  // top z -> boxes ending there
  double weight_ = 0;
  std::optional<Box> deck_;
};

}  // namespace jp
