// What the planners know about one open bin's placed items: boxes, weight, and the queries both
// planners need (support of a candidate base, collision). The checker has its own code for these.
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

  void Add(const Box& box, double weight);

  // Fraction of `candidate`'s base that rests on the floor or on the tops of placed items.
  double SupportFraction(const Box& candidate) const;
  bool Collides(const Box& candidate) const;

  const std::vector<Box>& boxes() const { return boxes_; }
  double weight() const { return weight_; }

 private:
  std::vector<Box> boxes_;
  std::unordered_map<Length, std::vector<int>> by_top_;  // top z -> boxes ending there
  double weight_ = 0;
  std::optional<Box> deck_;
};

}  // namespace jp
