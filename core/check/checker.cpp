#include "core/check/checker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <utility>

#include "core/check/orientation_rule.h"
#include "core/check/stability_check.h"
#include "core/check/voxel_check.h"
#include "core/stability/mass.h"

namespace jp {

namespace {

// The checker deliberately re-derives every geometric fact with its own few lines below instead
// of geometry.h, support or sequence code, so that one shared bug cannot pass its own check.

constexpr std::size_t kMaxViolations = 100;
constexpr double kSupportTolerance = 1e-9;
constexpr double kMinSupportSlack = 1e-12;
constexpr double kWeightTolerance = 1e-9;

using Kind = PlanLocation::Kind;

PlanLocation AtPlacement(std::size_t bin, std::size_t index) {
  return {Kind::kPlacement, bin, index};
}
PlanLocation AtBin(std::size_t bin) { return {Kind::kBin, bin, 0}; }

class Violations : public ViolationSink {
 public:
  // Full once a violation beyond the cap was seen; checks stop early then.
  bool full() const override { return capped_; }
  void Add(Violation violation) override {
    if (list_.size() >= kMaxViolations) {
      capped_ = true;
      return;
    }
    list_.push_back(std::move(violation));
  }
  void Add(PlanLocation where, std::string message, std::optional<PlanLocation> other = {},
           std::string tail = "") {
    Add(Violation{where, std::move(message), other, std::move(tail)});
  }
  CheckReport Take() {
    CheckReport report;
    report.found = std::move(list_);
    report.capped = capped_;
    for (const Violation& v : report.found) report.violations.push_back(Describe(v));
    if (capped_) report.violations.back() += " (report capped at 100 violations)";
    return report;
  }

 private:
  std::vector<Violation> list_;
  bool capped_ = false;
};

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

std::string Str(__int128 v) {
  if (v == 0) return "0";
  const bool negative = v < 0;
  std::string s;
  while (v != 0) {
    int digit = static_cast<int>(v % 10);
    s.push_back(static_cast<char>('0' + (digit < 0 ? -digit : digit)));
    v /= 10;
  }
  if (negative) s.push_back('-');
  std::reverse(s.begin(), s.end());
  return s;
}

std::string DimsText(const Dims& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

// A placement as the checker sees it: half-open extents on each axis.
struct Extent {
  Length lo[3];
  Length hi[3];
};

Extent ExtentOf(const Placement& p) {
  return {{p.position.x, p.position.y, p.position.z},
          {p.position.x + p.size[0], p.position.y + p.size[1], p.position.z + p.size[2]}};
}

Length Shared(const Extent& a, const Extent& b, int axis) {
  return std::min(a.hi[axis], b.hi[axis]) - std::max(a.lo[axis], b.lo[axis]);
}

double ContactArea(const Extent& a, const Extent& b) {
  const Length dx = Shared(a, b, 0), dy = Shared(a, b, 1);
  return dx > 0 && dy > 0 ? static_cast<double>(dx) * static_cast<double>(dy) : 0.0;
}

bool FitsEmptyBinSomehow(const ItemType& item, const BinType& bin) {
  if (item.weight > bin.max_weight) return false;
  for (const Dims& d : CheckedOrientations(item)) {
    if (d[0] <= bin.size[0] && d[1] <= bin.size[1] && d[2] <= bin.size[2]) return true;
  }
  return false;
}

// The planning buffer's margin along an axis of extent d: ceil(buffer x d), with the contract's
// relative tolerance of 1e-9 (docs/planners.md, "Planning buffer").
Length BufferMarginOf(double buffer, Length d) {
  if (buffer <= 0) return 0;
  const double exact = buffer * static_cast<double>(d);
  return static_cast<Length>(std::ceil(exact - 1e-9 * exact));
}

// With a buffer, some allowed orientation's reservation (x and y grown by their margins) must fit.
bool FitsEmptyBinWithBuffer(const ItemType& item, const BinType& bin, double buffer) {
  if (buffer <= 0) return FitsEmptyBinSomehow(item, bin);
  if (item.weight > bin.max_weight) return false;
  for (const Dims& d : CheckedOrientations(item)) {
    if (d[0] + BufferMarginOf(buffer, d[0]) <= bin.size[0] &&
        d[1] + BufferMarginOf(buffer, d[1]) <= bin.size[1] && d[2] <= bin.size[2]) {
      return true;
    }
  }
  return false;
}

class PlanChecker {
 public:
  PlanChecker(const Instance& instance, const Solution& solution, const CheckTolerances& tolerances)
      : in_(instance),
        sol_(solution),
        items_(instance.items()),
        tolerances_(tolerances),
        voxels_(HasShapes(instance.items())) {}

  CheckReport Run() {
    CheckUnits();
    for (std::size_t b = 0; b < sol_.bins.size() && !out_.full(); ++b) CheckBin(b);
    CheckSummary();
    return out_.Take();
  }

 private:
  bool ValidItem(int item) const { return item >= 0 && item < static_cast<int>(items_.size()); }

  std::string Sku(int item) const {
    return ValidItem(item) ? "sku " + items_[item].sku : "item index " + std::to_string(item);
  }

  // Where a unit is placed first; a scan, as it is only needed to report a duplicate.
  PlanLocation FirstPlacementOf(int item, std::int64_t unit) const {
    for (std::size_t b = 0; b < sol_.bins.size(); ++b) {
      const std::vector<Placement>& ps = sol_.bins[b].placements;
      for (std::size_t k = 0; k < ps.size(); ++k) {
        if (ps[k].item == item && ps[k].unit == unit) return AtPlacement(b, k);
      }
    }
    return AtPlacement(0, 0);  // unreachable: the unit was seen
  }

  // Every unit placed or declared unpacked exactly once.
  void CheckUnits() {
    std::vector<std::vector<char>> seen(items_.size());
    std::vector<std::int64_t> placed(items_.size(), 0), unpacked(items_.size(), 0);
    for (std::size_t i = 0; i < items_.size(); ++i) seen[i].assign(items_[i].quantity, 0);
    for (std::size_t b = 0; b < sol_.bins.size(); ++b) {
      const std::vector<Placement>& ps = sol_.bins[b].placements;
      for (std::size_t k = 0; k < ps.size(); ++k) {
        const Placement& p = ps[k];
        if (!ValidItem(p.item)) {
          out_.Add(AtPlacement(b, k), "names " + Sku(p.item) + ", which the order does not have");
          continue;
        }
        if (p.unit < 0 || p.unit >= items_[p.item].quantity) {
          out_.Add(AtPlacement(b, k), Sku(p.item) + " has unit " + std::to_string(p.unit) +
                                          ", outside [0, " +
                                          std::to_string(items_[p.item].quantity) + ")");
          continue;
        }
        if (seen[p.item][p.unit]) {
          out_.Add(AtPlacement(b, k),
                   "places " + Sku(p.item) + " unit " + std::to_string(p.unit) + " again, as",
                   FirstPlacementOf(p.item, p.unit), " does");
          continue;
        }
        seen[p.item][p.unit] = 1;
        ++placed[p.item];
      }
    }
    for (std::size_t k = 0; k < sol_.unpacked.size(); ++k) {
      const Unpacked& u = sol_.unpacked[k];
      const PlanLocation at{Kind::kUnpacked, 0, k};
      if (!ValidItem(u.item)) {
        out_.Add(at, "names " + Sku(u.item) + ", which the order does not have");
        continue;
      }
      if (u.quantity <= 0) {
        out_.Add(at, Sku(u.item) + " has quantity " + std::to_string(u.quantity));
        continue;
      }
      unpacked[u.item] += u.quantity;
    }
    for (std::size_t i = 0; i < items_.size(); ++i) {
      const std::int64_t accounted = placed[i] + unpacked[i];
      if (accounted != items_[i].quantity) {
        out_.Add({Kind::kItem, 0, i}, Sku(static_cast<int>(i)) + " has quantity " +
                                          std::to_string(items_[i].quantity) + " but " +
                                          std::to_string(placed[i]) + " placed and " +
                                          std::to_string(unpacked[i]) + " unpacked");
      }
    }
  }

  void CheckBin(std::size_t b) {
    const std::vector<Placement>& ps = sol_.bins[b].placements;
    if (ps.empty()) {
      out_.Add(AtBin(b), "holds no placements");
      return;
    }
    CheckPlacements(b, ps);
    CheckWeight(b, ps);
    CheckSequences(b, ps);
    if (voxels_) {  // an order with shapes: every unit is a voxel model (voxel_check.h)
      const bool well_formed = std::all_of(ps.begin(), ps.end(), [&](const Placement& p) {
        return ValidItem(p.item) && VoxelPoseProblem(in_, p).empty();
      });
      if (well_formed && !out_.full()) {
        if (masses_.empty()) masses_ = StabilityMasses(in_);
        CheckVoxelBin(in_, masses_, b, sol_.bins[b], tolerances_, out_);
      }
      return;
    }
    CheckPairs(b, ps);
    if (in_.options().buffer > 0) CheckBuffer(b, ps);
    CheckSupport(b, ps);
    // The stability rules need every placement to be a valid unit of the order.
    const bool well_formed = std::all_of(ps.begin(), ps.end(), [&](const Placement& p) {
      return ValidItem(p.item) && OrientationAllowed(items_[p.item], p.size);
    });
    if (well_formed && !out_.full()) {
      if (masses_.empty()) masses_ = StabilityMasses(in_);
      CheckBinStability(in_, masses_, b, sol_.bins[b], tolerances_, out_);
    }
  }

  void CheckPlacements(std::size_t b, const std::vector<Placement>& ps) {
    const Dims& bin = in_.bin().size;
    // A pallet lets units protrude by its overhang on each side in x and y (never in z).
    const Length allowed[3] = {in_.bin().overhang[0], in_.bin().overhang[1], 0};
    const std::string where = allowed[0] > 0 || allowed[1] > 0
                                  ? "the pallet " + DimsText(bin) + " with overhang " +
                                        std::to_string(allowed[0]) + ", " +
                                        std::to_string(allowed[1]) + " per side"
                                  : "the bin " + DimsText(bin);
    for (std::size_t k = 0; k < ps.size(); ++k) {
      const Placement& p = ps[k];
      const Extent e = ExtentOf(p);
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        inside = inside && e.lo[a] >= -allowed[a] && e.hi[a] <= bin[a] + allowed[a];
      }
      if (!inside) {
        out_.Add(AtPlacement(b, k), "at (" + std::to_string(p.position.x) + ", " +
                                        std::to_string(p.position.y) + ", " +
                                        std::to_string(p.position.z) + ") size " +
                                        DimsText(p.size) + " is not inside " + where);
      }
      if (ValidItem(p.item) && voxels_) {
        if (std::string problem = VoxelPoseProblem(in_, p); !problem.empty()) {
          out_.Add(AtPlacement(b, k), std::move(problem));
        }
      } else if (ValidItem(p.item)) {
        const ItemType& it = items_[p.item];
        if (!OrientationAllowed(it, p.size)) {
          out_.Add(AtPlacement(b, k), "has size " + DimsText(p.size) +
                                          ", not an allowed rotation of " + Sku(p.item) + "'s " +
                                          DimsText(it.size) + " (rotation, allowed_vertical)");
        }
      }
    }
  }

  void CheckWeight(std::size_t b, const std::vector<Placement>& ps) {
    const double max_weight = in_.bin().max_weight;
    if (!std::isfinite(max_weight)) return;
    double weight = 0;
    for (const Placement& p : ps) {
      if (ValidItem(p.item)) weight += items_[p.item].weight;
    }
    if (weight > max_weight * (1 + kWeightTolerance)) {
      out_.Add(AtBin(b), "weighs " + Num(weight) + ", over max_weight " + Num(max_weight));
    }
  }

  void CheckSequences(std::size_t b, const std::vector<Placement>& ps) {
    const int n = static_cast<int>(ps.size());
    std::vector<int> first(n, -1);  // the placement that has each sequence number
    for (int k = 0; k < n; ++k) {
      const int q = ps[k].sequence;
      if (q < 0 || q >= n) {
        out_.Add(AtPlacement(b, k),
                 "has sequence " + std::to_string(q) + ", outside [0, " + std::to_string(n) + ")");
      } else if (first[q] >= 0) {
        out_.Add(AtPlacement(b, k), "has sequence " + std::to_string(q) + ", as",
                 AtPlacement(b, first[q]), " does");
      } else {
        first[q] = k;
      }
    }
  }

  // Overlap and buildability from above, over pairs found by a sweep along x.
  void CheckPairs(std::size_t b, const std::vector<Placement>& ps) {
    const int n = static_cast<int>(ps.size());
    std::vector<Extent> ex(n);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) {
      ex[i] = ExtentOf(ps[i]);
      order[i] = i;
    }
    std::sort(order.begin(), order.end(), [&](int a, int c) { return ex[a].lo[0] < ex[c].lo[0]; });
    for (int s = 0; s < n && !out_.full(); ++s) {
      const int i = order[s];
      for (int t = s + 1; t < n && ex[order[t]].lo[0] < ex[i].hi[0] && !out_.full(); ++t) {
        const int j = order[t];
        if (Shared(ex[i], ex[j], 0) <= 0 || Shared(ex[i], ex[j], 1) <= 0) continue;
        if (Shared(ex[i], ex[j], 2) > 0) {
          out_.Add(AtPlacement(b, std::max(i, j)), "overlaps", AtPlacement(b, std::min(i, j)));
          continue;
        }
        // Footprints overlap, so one is above the other: the lower one must be placed first.
        const int low = ex[i].hi[2] <= ex[j].lo[2] ? i : j;
        const int high = low == i ? j : i;
        if (ps[low].sequence >= ps[high].sequence) {
          out_.Add(AtPlacement(b, high),
                   "has sequence " + std::to_string(ps[high].sequence) + " but lies above",
                   AtPlacement(b, low),
                   " (sequence " + std::to_string(ps[low].sequence) +
                       "): not buildable from above, the upper one must come later");
        }
      }
    }
  }

  // Planning buffer: each unit's reservation, grown by m = ceil(buffer x extent) along x and y
  // with the unit at offset floor(m / 2), must overlap no other unit's reservation, so real
  // boxes keep at least the buffer between them. Recomputed here from the real boxes.
  void CheckBuffer(std::size_t b, const std::vector<Placement>& ps) {
    const double buffer = in_.options().buffer;
    auto margin = [buffer](Length d) { return BufferMarginOf(buffer, d); };
    const int n = static_cast<int>(ps.size());
    std::vector<Extent> ex(n);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) {
      ex[i] = ExtentOf(ps[i]);
      for (int a = 0; a < 2; ++a) {
        const Length m = margin(ps[i].size[a]);
        ex[i].lo[a] -= m / 2;
        ex[i].hi[a] += m - m / 2;
      }
      order[i] = i;
    }
    std::sort(order.begin(), order.end(), [&](int a, int c) { return ex[a].lo[0] < ex[c].lo[0]; });
    for (int s = 0; s < n && !out_.full(); ++s) {
      const int i = order[s];
      for (int t = s + 1; t < n && ex[order[t]].lo[0] < ex[i].hi[0] && !out_.full(); ++t) {
        const int j = order[t];
        if (Shared(ex[i], ex[j], 0) <= 0 || Shared(ex[i], ex[j], 1) <= 0) continue;
        if (Shared(ex[i], ex[j], 2) <= 0) continue;
        out_.Add(AtPlacement(b, std::max(i, j)),
                 "is closer than options.buffer " + Num(buffer) + " allows to",
                 AtPlacement(b, std::min(i, j)), " (their buffer reservations overlap)");
      }
    }
  }

  void CheckSupport(std::size_t b, const std::vector<Placement>& ps) {
    const int n = static_cast<int>(ps.size());
    std::unordered_map<Length, std::vector<int>> by_top;
    std::vector<Extent> ex(n);
    for (int i = 0; i < n; ++i) {
      ex[i] = ExtentOf(ps[i]);
      by_top[ex[i].hi[2]].push_back(i);
    }
    const double min_support = in_.options().min_support;
    for (int i = 0; i < n && !out_.full(); ++i) {
      const double base = static_cast<double>(ps[i].size[0]) * static_cast<double>(ps[i].size[1]);
      if (!(base > 0)) continue;  // a bad size is reported as a rotation violation
      double support = 1.0;
      if (ex[i].lo[2] == 0 && in_.bin().is_pallet()) {
        // Only the deck [0, size) carries weight; what overhangs it rests on nothing.
        const Extent deck{{0, 0, -1}, {in_.bin().size[0], in_.bin().size[1], 0}};
        support = ContactArea(ex[i], deck) / base;
      } else if (ex[i].lo[2] != 0) {
        double area = 0;
        auto it = by_top.find(ex[i].lo[2]);
        if (it != by_top.end()) {
          for (int j : it->second) {
            if (j != i) area += ContactArea(ex[i], ex[j]);
          }
        }
        support = area / base;
      }
      if (!(std::fabs(ps[i].support - support) <= kSupportTolerance)) {
        out_.Add(AtPlacement(b, i), "declares support " + Num(ps[i].support) + " but rests on " +
                                        Num(support) + " of its base");
      }
      if (support < min_support - kMinSupportSlack) {
        out_.Add(AtPlacement(b, i), "rests on " + Num(support) +
                                        " of its base, below min_support " + Num(min_support));
      }
    }
  }

  void CheckSummary() {
    if (!sol_.top_down_buildable) {
      out_.Add({Kind::kTopDownBuildable}, "is false: the plan says it is not buildable from above");
    }
    Volume packable = 0;
    for (std::size_t i = 0; i < items_.size(); ++i) {
      const ItemType& it = items_[i];
      if (voxels_) {
        if (masses_.empty()) masses_ = StabilityMasses(in_);
        packable += VoxelPackableVolume(in_, masses_, static_cast<int>(i)) * it.quantity;
        continue;
      }
      if (!FitsEmptyBinWithBuffer(it, in_.bin(), in_.options().buffer)) continue;
      // Under stricter stability rules a unit that cannot stand alone is never packed.
      if (in_.strict_stability()) {
        if (masses_.empty()) masses_ = StabilityMasses(in_);
        if (!StandsAloneInEmptyBin(in_, masses_, static_cast<int>(i))) continue;
      }
      packable += Volume{it.size[0]} * it.size[1] * it.size[2] * it.quantity;
    }
    const Volume bin = Volume{in_.bin().size[0]} * in_.bin().size[1] * in_.bin().size[2];
    const Volume bound = (packable + bin - 1) / bin;
    if (Volume{sol_.volume_lower_bound} != bound) {
      out_.Add({Kind::kVolumeLowerBound},
               "is " + std::to_string(sol_.volume_lower_bound) + ", expected " + Str(bound));
    }
  }

  const Instance& in_;
  const Solution& sol_;
  const std::vector<ItemType>& items_;
  const CheckTolerances& tolerances_;
  std::vector<double> masses_;  // StabilityMasses, when a bin needs them
  bool voxels_ = false;         // the order has shapes: voxel rules (voxel_check.h)
  Violations out_;
};

}  // namespace

std::string Describe(const PlanLocation& at) {
  switch (at.kind) {
    case Kind::kPlacement:
      return "bin " + std::to_string(at.bin) + " placement " + std::to_string(at.index);
    case Kind::kBin: return "bin " + std::to_string(at.bin);
    case Kind::kUnpacked: return "unpacked entry " + std::to_string(at.index);
    case Kind::kItem: return "item line " + std::to_string(at.index);
    case Kind::kVolumeLowerBound: return "volume_lower_bound";
    case Kind::kTopDownBuildable: return "top_down_buildable";
  }
  return "plan";
}

std::string Describe(const Violation& v) {
  std::string out = Describe(v.where) + ": " + v.message;
  if (v.other) out += " " + Describe(*v.other);
  return out + v.tail;
}

CheckReport CheckPlan(const Instance& instance, const Solution& solution,
                      const CheckTolerances& tolerances) {
  return PlanChecker(instance, solution, tolerances).Run();
}

}  // namespace jp
