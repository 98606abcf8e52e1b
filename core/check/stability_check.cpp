#include "core/check/stability_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>

#include "core/check/orientation_rule.h"
#include "core/stability/lp.h"

namespace jp {

namespace {

// Everything below is the checker's own: contacts from the placements' integer extents, the load
// path (docs/stability.md, "Checker"), and the equilibrium LP. Nothing comes from the planners'
// load_path / equilibrium / stability_model code, so one bug cannot pass its own check.

namespace bg = boost::geometry;
using HullPoint = bg::model::d2::point_xy<double>;
using HullPolygon = bg::model::polygon<HullPoint>;
using HullBoundary = bg::model::linestring<HullPoint>;
using HullPoints = bg::model::multi_point<HullPoint>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// On top of the caller's tolerances, figures and limits may differ by this fraction of the bin's
// largest extent (lengths) or of its total mass (kg): sums in another order differ in the last
// bits, and a planner's figure exactly at a limit must not fail here.
constexpr double kRelativeSlack = 1e-9;
constexpr int kGenerators = 8;  // friction pyramid edges per corner force
// Unit tangent directions at 45-degree steps, written out so that the zeros are exact.
constexpr double kHalfRoot2 = 0.70710678118654752440;
constexpr double kTangentX[kGenerators] = {1,  kHalfRoot2,  0, -kHalfRoot2,
                                           -1, -kHalfRoot2, 0, kHalfRoot2};
constexpr double kTangentY[kGenerators] = {0, kHalfRoot2,  1,  kHalfRoot2,
                                           0, -kHalfRoot2, -1, -kHalfRoot2};

using Kind = PlanLocation::Kind;

std::string Num(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

struct Rect {
  Length x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct Unit {
  Length lo[3]{}, hi[3]{};
  double mass = 0;
  const ItemType* item = nullptr;
  int sequence = 0;
  std::vector<int> below;  // support edges it rests on, by ascending lower unit
  std::vector<int> above;  // support edges resting on it, by ascending upper unit
};

// The floor's contact under a unit at z = 0: its whole base, or on a pallet only the part over
// the deck [0, size) (nullopt when none is: it rests on nothing).
std::optional<Rect> FloorRect(const Unit& u, const BinType& bin) {
  if (!bin.is_pallet()) return Rect{u.lo[0], u.lo[1], u.hi[0], u.hi[1]};
  const Rect r{std::max<Length>(u.lo[0], 0), std::max<Length>(u.lo[1], 0),
               std::min(u.hi[0], bin.size[0]), std::min(u.hi[1], bin.size[1])};
  if (r.x0 >= r.x1 || r.y0 >= r.y1) return std::nullopt;
  return r;
}

// `upper` rests on `lower` over `rect`, the footprint overlap at upper's base height.
struct SupportEdge {
  int upper = 0, lower = 0;
  Rect rect;
  double area = 0;
};

// The convex hull of a unit's contact region, and its boundary for distances.
struct ContactRegion {
  HullPolygon hull;
  HullBoundary boundary;
};

// The load path with some units placed (`active`): per unit what rests on it and where its
// resultant lies; per support edge the share passed down and the point where it acts.
struct LoadPath {
  std::vector<char> active;
  std::vector<double> load, rx, ry, margin;
  std::vector<double> force, px, py;
};

double SignedDistance(const ContactRegion& region, double x, double y) {
  const HullPoint p(x, y);
  const double d = bg::distance(p, region.boundary);
  return bg::covered_by(p, region.hull) ? d : -d;
}

ContactRegion RegionOf(const std::vector<Rect>& rects) {
  HullPoints corners;
  for (const Rect& r : rects) {
    for (Length x : {r.x0, r.x1}) {
      for (Length y : {r.y0, r.y1}) {
        bg::append(corners, HullPoint(static_cast<double>(x), static_cast<double>(y)));
      }
    }
  }
  ContactRegion region;
  bg::convex_hull(corners, region.hull);
  for (const HullPoint& p : region.hull.outer()) region.boundary.push_back(p);
  return region;
}

// ---- Equilibrium -------------------------------------------------------------------------

// A contact of the equilibrium LP: its columns push body `a`, and `b` (-1: floor or wall) by
// the opposite (action and reaction share the variables).
struct Contact {
  int a = 0, b = -1;
  int first_column = 0, columns = 0;
};
// One non-negative variable: its force (x, y, z) and torque about each body's centre.
struct Column {
  std::array<double, 6> on_a{}, on_b{};
};

struct LoadCase {
  double lateral_x = 0, lateral_y = 0;  // in g
  std::string name;
};

// Static equilibrium of the active units, step by step. Each step first solves only some of the
// units the new one loads (see Step), holding every other contact force at the last solution; a
// feasible part plus the held forces is a feasible whole. Only if every part fails does it solve
// the whole stack, so every answer is the whole stack's.
class EquilibriumCheck {
 public:
  EquilibriumCheck(const std::vector<Unit>& units, const std::vector<SupportEdge>& edges,
                   const BinType& bin, const StabilityOptions& options, StabilityCheckStats* stats)
      : units_(units), friction_(options.friction), stats_(stats) {
    scale_length_ = static_cast<double>(std::max({bin.size[0], bin.size[1], bin.size[2]}));
    for (const Unit& u : units_) scale_mass_ = std::max(scale_mass_, u.mass);
    if (options.lateral_g > 0) {
      const double g = options.lateral_g;
      const std::string s = "gravity and lateral_g " + Num(g) + " along ";
      cases_ = {{g, 0, s + "+x"}, {-g, 0, s + "-x"}, {0, g, s + "+y"}, {0, -g, s + "-y"}};
    } else {
      cases_ = {{0, 0, "gravity"}};
    }
    body_contacts_.resize(units_.size());
    floor_contact_.assign(units_.size(), -1);
    BuildContacts(edges, bin);
    values_.assign(cases_.size(), std::vector<double>(columns_.size(), 0.0));
    body_stamp_.assign(units_.size(), 0);
    contact_stamp_.assign(contacts_.size(), 0);
  }

  // After some units became active: `tiers` are ever larger sets of units to solve for, each
  // holding the others' contact forces (e.g. the units under the new one's footprint, then all
  // it loads); the whole stack comes last. Returns the load cases that fail (empty: all balance).
  std::vector<std::string> Step(const std::vector<char>& active,
                                const std::vector<std::vector<int>>& tiers, int placed) {
    if (placed >= 0 && cases_.size() == 1 && cases_[0].lateral_x == 0 && cases_[0].lateral_y == 0 &&
        floor_contact_[placed] >= 0) {
      // Gravity alone on a new unit on the floor (nothing rests on it yet): its weight spread
      // evenly over the generators of its base's corners balances it exactly (the tangents
      // cancel, the corners are symmetric about its centre), with no force on its neighbours.
      const Contact& c = contacts_[floor_contact_[placed]];
      for (int k = c.first_column; k < c.first_column + c.columns; ++k) {
        values_[0][k] = units_[placed].mass / scale_mass_ / c.columns;
      }
      if (stats_) ++stats_->floor_steps;
      return {};
    }
    std::vector<int> all;
    for (int u = 0; u < static_cast<int>(units_.size()); ++u) {
      if (active[u]) all.push_back(u);
    }
    std::vector<std::string> failed;
    for (std::size_t c = 0; c < cases_.size(); ++c) {
      bool balanced = false;
      std::size_t tried = 0;  // size of the last set solved: a larger one may succeed
      for (const std::vector<int>& tier : tiers) {
        if (tier.size() <= tried || tier.size() >= all.size()) continue;
        if (stats_ && tried > 0) ++stats_->larger_set_solves;
        tried = tier.size();
        if ((balanced = Solve(c, active, tier))) break;
      }
      if (!balanced) {
        if (stats_ && tried > 0) ++stats_->whole_stack_solves;
        balanced = Solve(c, active, all);
      }
      if (!balanced) failed.push_back(cases_[c].name);
    }
    return failed;
  }

 private:
  std::array<double, 3> Arm(int body, double x, double y, double z) const {
    const Unit& u = units_[body];
    // Doubled coordinates keep the centre integral; arms are in units of the bin's extent.
    const double d = 2 * scale_length_;
    return {(2 * x - static_cast<double>(u.lo[0] + u.hi[0])) / d,
            (2 * y - static_cast<double>(u.lo[1] + u.hi[1])) / d,
            (2 * z - static_cast<double>(u.lo[2] + u.hi[2])) / d};
  }

  static std::array<double, 6> Wrench(const std::array<double, 3>& r,
                                      const std::array<double, 3>& f) {
    return {f[0],
            f[1],
            f[2],
            r[1] * f[2] - r[2] * f[1],
            r[2] * f[0] - r[0] * f[2],
            r[0] * f[1] - r[1] * f[0]};
  }

  // Forces at the given corners along `directions`, pushing a (the opposite on b).
  void AddContact(int a, int b, const std::vector<std::array<double, 3>>& corners,
                  const std::vector<std::array<double, 3>>& directions) {
    Contact c;
    c.a = a;
    c.b = b;
    c.first_column = static_cast<int>(columns_.size());
    for (const auto& p : corners) {
      for (const auto& f : directions) {
        Column col;
        col.on_a = Wrench(Arm(a, p[0], p[1], p[2]), f);
        if (b >= 0) col.on_b = Wrench(Arm(b, p[0], p[1], p[2]), {-f[0], -f[1], -f[2]});
        columns_.push_back(col);
      }
    }
    c.columns = static_cast<int>(columns_.size()) - c.first_column;
    const int id = static_cast<int>(contacts_.size());
    contacts_.push_back(c);
    body_contacts_[a].push_back(id);
    if (b >= 0) body_contacts_[b].push_back(id);
  }

  void AddHorizontal(int upper, int lower, const Rect& r, Length z) {
    std::vector<std::array<double, 3>> corners;
    for (Length x : {r.x0, r.x1}) {
      for (Length y : {r.y0, r.y1}) {
        corners.push_back({static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)});
      }
    }
    std::vector<std::array<double, 3>> pyramid;
    for (int j = 0; j < kGenerators; ++j) {
      pyramid.push_back({friction_ * kTangentX[j], friction_ * kTangentY[j], 1.0});
    }
    AddContact(upper, lower, corners, pyramid);
  }

  // A vertical contact in the plane axis = at, over [lo1, hi1) x [lo2, hi2) of the other two
  // axes (in ascending order), pushing `a` along `sign` * axis.
  void AddSide(int a, int b, int axis, Length at, const Length lo[3], const Length hi[3],
               double sign) {
    const int u = axis == 0 ? 1 : 0;
    const int v = 2;
    std::vector<std::array<double, 3>> corners;
    for (Length s : {lo[u], hi[u]}) {
      for (Length t : {lo[v], hi[v]}) {
        std::array<double, 3> p{};
        p[axis] = static_cast<double>(at);
        p[u] = static_cast<double>(s);
        p[v] = static_cast<double>(t);
        corners.push_back(p);
      }
    }
    std::array<double, 3> n{};
    n[axis] = sign;
    AddContact(a, b, corners, {n});
  }

  void BuildContacts(const std::vector<SupportEdge>& edges, const BinType& bin) {
    const int n = static_cast<int>(units_.size());
    for (int i = 0; i < n; ++i) {
      const Unit& u = units_[i];
      if (u.lo[2] != 0) continue;
      const std::optional<Rect> floor = FloorRect(u, bin);
      if (!floor) continue;
      // The shortcut in Step holds only for a whole base on the floor (symmetric corners).
      const bool whole_base = floor->x0 == u.lo[0] && floor->y0 == u.lo[1] &&
                              floor->x1 == u.hi[0] && floor->y1 == u.hi[1];
      if (whole_base) floor_contact_[i] = static_cast<int>(contacts_.size());
      AddHorizontal(i, -1, *floor, 0);
    }
    for (const SupportEdge& e : edges)
      AddHorizontal(e.upper, e.lower, e.rect, units_[e.upper].lo[2]);
    // Side contacts: faces touching with a positive overlap area, found by a sweep along x.
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return units_[a].lo[0] != units_[b].lo[0] ? units_[a].lo[0] < units_[b].lo[0] : a < b;
    });
    for (int s = 0; s < n; ++s) {
      const Unit& p = units_[order[s]];
      for (int t = s + 1; t < n && units_[order[t]].lo[0] <= p.hi[0]; ++t) {
        const Unit& q = units_[order[t]];
        Length lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::max(p.lo[a], q.lo[a]);
          hi[a] = std::min(p.hi[a], q.hi[a]);
        }
        const int ip = order[s], iq = order[t];
        if (hi[0] == lo[0] && hi[1] > lo[1] && hi[2] > lo[2]) {
          // Touching along x: the right one is pushed +x.
          const bool q_right = q.lo[0] == p.hi[0];
          AddSide(q_right ? iq : ip, q_right ? ip : iq, 0, lo[0], lo, hi, 1.0);
        } else if (hi[1] == lo[1] && hi[0] > lo[0] && hi[2] > lo[2]) {
          const bool q_back = q.lo[1] == p.hi[1];
          AddSide(q_back ? iq : ip, q_back ? ip : iq, 1, lo[1], lo, hi, 1.0);
        }
      }
    }
    if (!bin.walls) return;
    for (int i = 0; i < n; ++i) {
      const Unit& u = units_[i];
      for (int axis = 0; axis < 2; ++axis) {
        if (u.lo[axis] == 0) AddSide(i, -1, axis, 0, u.lo, u.hi, 1.0);
        if (u.hi[axis] == bin.size[axis]) AddSide(i, -1, axis, u.hi[axis], u.lo, u.hi, -1.0);
      }
    }
  }

  // Balances `bodies` (active) with their contacts among themselves and to the ground as
  // variables, and every other active contact on them held at values_[c].
  bool Solve(std::size_t load_case, const std::vector<char>& active,
             const std::vector<int>& bodies) {
    ++stamp_;
    for (std::size_t k = 0; k < bodies.size(); ++k) body_stamp_[bodies[k]] = stamp_;
    auto in_set = [&](int body) { return body < 0 || body_stamp_[body] == stamp_; };
    LinearProgram lp;
    std::vector<int> first_row(units_.size(), -1);
    const LoadCase& lc = cases_[load_case];
    for (int body : bodies) {
      const double w = units_[body].mass / scale_mass_;
      const double external[6] = {w * lc.lateral_x, w * lc.lateral_y, -w, 0, 0, 0};
      first_row[body] = static_cast<int>(lp.row_lo.size());
      for (int r = 0; r < 6; ++r) lp.AddRow(-external[r], -external[r]);
    }
    std::vector<double>& values = values_[load_case];
    std::vector<std::pair<int, int>> variables;  // (lp column, column)
    for (int body : bodies) {
      for (int id : body_contacts_[body]) {
        if (contact_stamp_[id] == stamp_) continue;
        contact_stamp_[id] = stamp_;
        const Contact& c = contacts_[id];
        if (!active[c.a] || (c.b >= 0 && !active[c.b])) continue;
        if (in_set(c.a) && in_set(c.b)) {
          for (int k = c.first_column; k < c.first_column + c.columns; ++k) {
            const int col = lp.AddColumn(0, kLpInfinity, 0);
            variables.push_back({col, k});
            for (int r = 0; r < 6; ++r) {
              if (columns_[k].on_a[r] != 0) lp.Set(first_row[c.a] + r, col, columns_[k].on_a[r]);
              if (c.b >= 0 && columns_[k].on_b[r] != 0) {
                lp.Set(first_row[c.b] + r, col, columns_[k].on_b[r]);
              }
            }
          }
        } else {  // held: move its wrench on the body in the set to the right-hand side
          const bool on_a = in_set(c.a);
          const int row = first_row[on_a ? c.a : c.b];
          for (int k = c.first_column; k < c.first_column + c.columns; ++k) {
            if (values[k] == 0) continue;
            const std::array<double, 6>& w = on_a ? columns_[k].on_a : columns_[k].on_b;
            for (int r = 0; r < 6; ++r) {
              lp.row_lo[row + r] -= w[r] * values[k];
              lp.row_hi[row + r] -= w[r] * values[k];
            }
          }
        }
      }
    }
    const LpResult result = SolveLp(lp);
    if (stats_) {
      ++stats_->lp_solves;
      stats_->lp_seconds += result.seconds;
    }
    if (!result.feasible) return false;
    for (const auto& [col, k] : variables) values[k] = result.x[col];
    return true;
  }

  const std::vector<Unit>& units_;
  double friction_;
  StabilityCheckStats* stats_;
  double scale_length_ = 1, scale_mass_ = 0;
  std::vector<LoadCase> cases_;
  std::vector<Contact> contacts_;
  std::vector<Column> columns_;
  std::vector<std::vector<int>> body_contacts_;
  std::vector<int> floor_contact_;           // per unit, -1 if not on the floor
  std::vector<std::vector<double>> values_;  // per load case, per column: the last solution
  std::vector<std::int64_t> body_stamp_, contact_stamp_;
  std::int64_t stamp_ = 0;
};

// ---- One bin -----------------------------------------------------------------------------

class BinCheck {
 public:
  BinCheck(const Instance& instance, const std::vector<double>& masses, std::size_t bin,
           const PackedBin& packed, const CheckTolerances& tolerances, ViolationSink& out,
           StabilityCheckStats* stats)
      : in_(instance),
        masses_(masses),
        bin_(bin),
        packed_(packed),
        ps_(packed.placements),
        tol_(tolerances),
        out_(out),
        stats_(stats) {}

  void Run() {
    BuildUnits();
    FindSupports();
    BuildRegions();
    LoadPath final_path = NewPath();
    std::fill(final_path.active.begin(), final_path.active.end(), 1);
    for (int u : by_height_) Evaluate(u, final_path);
    CheckDeclared(final_path);
    CheckLoads(final_path);
    CheckStackable();
    CheckPickClassResting();
    CheckPickClassSequence();
    CheckCog();
    if (in_.options().stability.level != StabilityLevel::kSupport && !out_.full()) CheckSteps();
  }

  // The com and equilibrium rules only, step by step.
  void RunSteps() {
    BuildUnits();
    FindSupports();
    BuildRegions();
    if (in_.options().stability.level != StabilityLevel::kSupport) CheckSteps();
  }

 private:
  PlanLocation At(int u) const { return {Kind::kPlacement, bin_, static_cast<std::size_t>(u)}; }
  void Add(PlanLocation where, std::string message, std::optional<PlanLocation> other = {},
           std::string tail = "") {
    out_.Add({where, std::move(message), other, std::move(tail)});
  }

  void BuildUnits() {
    const int n = static_cast<int>(ps_.size());
    units_.resize(n);
    double total_mass = 0;
    for (int i = 0; i < n; ++i) {
      const Placement& p = ps_[i];
      Unit& u = units_[i];
      const Length lo[3] = {p.position.x, p.position.y, p.position.z};
      for (int a = 0; a < 3; ++a) {
        u.lo[a] = lo[a];
        u.hi[a] = lo[a] + p.size[a];
      }
      u.mass = masses_[p.item];
      u.item = &in_.items()[p.item];
      u.sequence = p.sequence;
      total_mass += u.mass;
    }
    const Dims& b = in_.bin().size;
    length_slack_ = kRelativeSlack * static_cast<double>(std::max({b[0], b[1], b[2]}));
    mass_slack_ = kRelativeSlack * total_mass;
    by_height_.resize(n);
    for (int i = 0; i < n; ++i) by_height_[i] = i;
    std::sort(by_height_.begin(), by_height_.end(), [&](int a, int c) {
      return units_[a].lo[2] != units_[c].lo[2] ? units_[a].lo[2] > units_[c].lo[2] : a < c;
    });
  }

  // Support edges: per height, the units whose base is there against those whose top is, by a
  // sweep along x with lists of the intervals still open.
  void FindSupports() {
    const int n = static_cast<int>(units_.size());
    std::unordered_map<Length, std::pair<std::vector<int>, std::vector<int>>> at;  // tops, bases
    for (int i = 0; i < n; ++i) at[units_[i].hi[2]].first.push_back(i);
    for (int i = 0; i < n; ++i) {
      if (units_[i].lo[2] == 0) continue;
      auto it = at.find(units_[i].lo[2]);
      if (it != at.end()) it->second.second.push_back(i);
    }
    auto by_x = [&](int a, int c) {
      return units_[a].lo[0] != units_[c].lo[0] ? units_[a].lo[0] < units_[c].lo[0] : a < c;
    };
    for (auto& [z, lists] : at) {
      std::vector<int>& lowers = lists.first;
      std::vector<int>& uppers = lists.second;
      if (uppers.empty()) continue;
      std::sort(lowers.begin(), lowers.end(), by_x);
      std::sort(uppers.begin(), uppers.end(), by_x);
      std::vector<int> open_lowers, open_uppers;
      std::size_t l = 0, u = 0;
      while (l < lowers.size() || u < uppers.size()) {
        const bool take_lower =
            u == uppers.size() ||
            (l < lowers.size() && units_[lowers[l]].lo[0] <= units_[uppers[u]].lo[0]);
        const int next = take_lower ? lowers[l++] : uppers[u++];
        std::vector<int>& others = take_lower ? open_uppers : open_lowers;
        const Length x = units_[next].lo[0];
        for (std::size_t k = 0; k < others.size();) {
          if (units_[others[k]].hi[0] <= x) {  // closed for good: x only grows
            others[k] = others.back();
            others.pop_back();
            continue;
          }
          const int up = take_lower ? others[k] : next;
          const int low = take_lower ? next : others[k];
          const Unit& a = units_[up];
          const Unit& b = units_[low];
          const Length y0 = std::max(a.lo[1], b.lo[1]), y1 = std::min(a.hi[1], b.hi[1]);
          if (y1 > y0 && up != low) {
            SupportEdge e;
            e.upper = up;
            e.lower = low;
            e.rect = {std::max(a.lo[0], b.lo[0]), y0, std::min(a.hi[0], b.hi[0]), y1};
            e.area = static_cast<double>(e.rect.x1 - e.rect.x0) * static_cast<double>(y1 - y0);
            edges_.push_back(e);
          }
          ++k;
        }
        (take_lower ? open_lowers : open_uppers).push_back(next);
      }
    }
    for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
      units_[edges_[e].upper].below.push_back(e);
      units_[edges_[e].lower].above.push_back(e);
    }
    for (Unit& unit : units_) {
      std::sort(unit.below.begin(), unit.below.end(),
                [&](int a, int c) { return edges_[a].lower < edges_[c].lower; });
      std::sort(unit.above.begin(), unit.above.end(),
                [&](int a, int c) { return edges_[a].upper < edges_[c].upper; });
    }
  }

  void BuildRegions() {
    regions_.resize(units_.size());
    for (std::size_t i = 0; i < units_.size(); ++i) {
      const Unit& u = units_[i];
      std::vector<Rect> rects;
      if (u.lo[2] == 0) {
        // The floor: the whole base (on a pallet, its part over the deck).
        if (std::optional<Rect> floor = FloorRect(u, in_.bin())) rects.push_back(*floor);
      } else {
        for (int e : u.below) rects.push_back(edges_[e].rect);
      }
      if (!rects.empty()) regions_[i] = RegionOf(rects);
    }
  }

  LoadPath NewPath() const {
    LoadPath p;
    const std::size_t n = units_.size(), m = edges_.size();
    p.active.assign(n, 0);
    p.load.assign(n, 0);
    p.rx.assign(n, 0);
    p.ry.assign(n, 0);
    p.margin.assign(n, kNaN);
    p.force.assign(m, 0);
    p.px.assign(m, 0);
    p.py.assign(m, 0);
    return p;
  }

  // One unit's resultant and margin from the active shares on it, and its shares down. Units
  // are evaluated top before bottom (an upper's base is a lower's top, so by base height).
  void Evaluate(int u, LoadPath& p) const {
    const Unit& t = units_[u];
    double load = 0, mx = 0, my = 0;
    for (int e : t.above) {
      if (!p.active[edges_[e].upper]) continue;
      load += p.force[e];
      mx += p.force[e] * p.px[e];
      my += p.force[e] * p.py[e];
    }
    const double total = t.mass + load;
    const double cx = 0.5 * static_cast<double>(t.lo[0] + t.hi[0]);
    const double cy = 0.5 * static_cast<double>(t.lo[1] + t.hi[1]);
    const double rx = (t.mass * cx + mx) / total, ry = (t.mass * cy + my) / total;
    p.load[u] = load;
    p.rx[u] = rx;
    p.ry[u] = ry;
    const bool touches = t.lo[2] == 0 ? FloorRect(t, in_.bin()).has_value() : !t.below.empty();
    p.margin[u] = touches ? SignedDistance(regions_[u], rx, ry) : kNaN;
    double area = 0;
    for (int e : t.below) area += edges_[e].area;
    for (int e : t.below) {
      const Rect& r = edges_[e].rect;
      p.force[e] = total * edges_[e].area / area;
      p.px[e] = std::clamp(rx, static_cast<double>(r.x0), static_cast<double>(r.x1));
      p.py[e] = std::clamp(ry, static_cast<double>(r.y0), static_cast<double>(r.y1));
    }
  }

  static bool Agrees(double declared, double recomputed, double tolerance, double slack) {
    if (std::isinf(tolerance)) return true;  // the caller does not check this figure
    // NaN declares nothing (a plan document without the figure, or a null com_margin): the
    // rules themselves are still checked from the recomputed figures.
    if (std::isnan(declared)) return true;
    if (std::isnan(recomputed)) return false;
    return std::fabs(declared - recomputed) <= tolerance + slack;
  }

  void CheckDeclared(const LoadPath& path) {
    for (int u = 0; u < static_cast<int>(units_.size()) && !out_.full(); ++u) {
      const Placement& p = ps_[u];
      if (!Agrees(p.load, path.load[u], tol_.mass_kg, mass_slack_)) {
        Add(At(u), "declares load " + Num(p.load, 10) + " kg but carries " + Num(path.load[u], 10) +
                       " kg");
      }
      if (!Agrees(p.com_margin, path.margin[u], tol_.length_ticks, length_slack_)) {
        const std::string declared =
            std::isnan(p.com_margin) ? "none (NaN)" : Num(p.com_margin, 10);
        Add(At(u), "declares com_margin " + declared + " but " +
                       (std::isnan(path.margin[u])
                            ? std::string("touches nothing below (NaN)")
                            : "its margin is " + Num(path.margin[u], 10) + " ticks"));
      }
    }
  }

  void CheckLoads(const LoadPath& path) {
    for (int u = 0; u < static_cast<int>(units_.size()) && !out_.full(); ++u) {
      const double max_load = units_[u].item->max_load;
      if (path.load[u] > max_load + mass_slack_) {
        Add(At(u), "carries " + Num(path.load[u]) + " kg, max_load " + Num(max_load));
      }
    }
  }

  void CheckStackable() {
    for (const SupportEdge& e : edges_) {
      if (out_.full()) return;
      if (!units_[e.lower].item->stackable) Add(At(e.upper), "rests on unstackable", At(e.lower));
    }
  }

  // No unit rests, directly or through the units under it, on one two or more classes above.
  void CheckPickClassResting() {
    const int n = static_cast<int>(units_.size());
    struct Deepest {
      int pick_class = 0, unit = -1;
      bool direct = false;
    };
    std::vector<Deepest> under(n);  // the highest class anywhere under each unit
    for (auto it = by_height_.rbegin(); it != by_height_.rend() && !out_.full(); ++it) {
      const int u = *it;
      Deepest best;
      for (int e : units_[u].below) {
        const int l = edges_[e].lower;
        const Deepest direct{units_[l].item->pick_class, l, true};
        const Deepest through{under[l].pick_class, under[l].unit, false};
        for (const Deepest& d : {direct, through}) {
          if (d.pick_class > best.pick_class) best = {d.pick_class, d.unit, d.direct};
        }
      }
      under[u] = best;
      const int mine = units_[u].item->pick_class;
      if (mine > 0 && best.pick_class >= mine + 2) {
        Add(At(u), "pick_class " + std::to_string(mine) + " rests on", At(best.unit),
            " of pick_class " + std::to_string(best.pick_class) +
                (best.direct ? "" : ", through the units under it"));
      }
    }
  }

  // Units two or more classes apart keep their order in the sequence.
  void CheckPickClassSequence() {
    std::vector<int> order(units_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int c) { return units_[a].sequence < units_[c].sequence; });
    int highest = 0, highest_unit = -1;
    for (int u : order) {
      if (out_.full()) return;
      const int mine = units_[u].item->pick_class;
      if (mine == 0) continue;
      if (highest >= mine + 2) {
        Add(At(u), "pick_class " + std::to_string(mine) + " is placed after", At(highest_unit),
            " of pick_class " + std::to_string(highest));
      }
      if (mine > highest) {
        highest = mine;
        highest_unit = u;
      }
    }
  }

  void CheckCog() {
    double mass = 0, mx = 0, my = 0, mz = 0;
    Length height = 0;
    for (const Unit& u : units_) {
      mass += u.mass;
      mx += u.mass * 0.5 * static_cast<double>(u.lo[0] + u.hi[0]);
      my += u.mass * 0.5 * static_cast<double>(u.lo[1] + u.hi[1]);
      mz += u.mass * 0.5 * static_cast<double>(u.lo[2] + u.hi[2]);
      height = std::max(height, u.hi[2]);
    }
    const std::array<double, 3> cog = {mx / mass, my / mass, mz / mass};
    auto text = [](const std::array<double, 3>& v, int digits) {
      return "(" + Num(v[0], digits) + ", " + Num(v[1], digits) + ", " + Num(v[2], digits) + ")";
    };
    bool agrees = true;
    for (int a = 0; a < 3; ++a) {
      agrees = agrees && Agrees(packed_.cog[a], cog[a], tol_.length_ticks, length_slack_);
    }
    const PlanLocation at{Kind::kBin, bin_, 0};
    if (!agrees) {
      Add(at, "declares cog " + text(packed_.cog, 10) + " but its centre of gravity is " +
                  text(cog, 10));
    }
    if (!in_.bin().cog_window) return;
    const CogWindow& w = *in_.bin().cog_window;
    const double s = length_slack_;
    if (cog[0] < static_cast<double>(w.x_lo) - s || cog[0] > static_cast<double>(w.x_hi) + s ||
        cog[1] < static_cast<double>(w.y_lo) - s || cog[1] > static_cast<double>(w.y_hi) + s) {
      Add(at, "centre of gravity " + text(cog, 6) + " lies outside cog_window x [" +
                  std::to_string(w.x_lo) + ", " + std::to_string(w.x_hi) + "], y [" +
                  std::to_string(w.y_lo) + ", " + std::to_string(w.y_hi) + "]");
    }
    const double top = w.max_height_fraction * static_cast<double>(height);
    if (cog[2] > top + s) {
      Add(at, "centre of gravity height " + Num(cog[2]) + " is over " + Num(w.max_height_fraction) +
                  " of the load height " + std::to_string(height));
    }
  }

  // Whether the sequence is a permutation with every support before what rests on it; else the
  // steps are undefined (reported by the checker) and only the final stack is checked.
  bool SequenceIsBuildOrder() const {
    const int n = static_cast<int>(units_.size());
    std::vector<char> seen(n, 0);
    for (const Unit& u : units_) {
      if (u.sequence < 0 || u.sequence >= n || seen[u.sequence]) return false;
      seen[u.sequence] = 1;
    }
    for (const SupportEdge& e : edges_) {
      if (units_[e.lower].sequence >= units_[e.upper].sequence) return false;
    }
    return true;
  }

  // kCom and kEquilibrium: the stack after every step of the sequence.
  void CheckSteps() {
    const int n = static_cast<int>(units_.size());
    const StabilityOptions& options = in_.options().stability;
    std::vector<std::vector<int>> steps;  // the units each step adds
    if (SequenceIsBuildOrder()) {
      steps.assign(n, {});
      for (int u = 0; u < n; ++u) steps[units_[u].sequence] = {u};
    } else {
      steps.push_back(by_height_);
    }
    std::optional<EquilibriumCheck> equilibrium;
    if (options.level == StabilityLevel::kEquilibrium) {
      equilibrium.emplace(units_, edges_, in_.bin(), options, stats_);
    }
    LoadPath path = NewPath();
    std::vector<char> reported(n, 0), in_closure(n, 0);
    const double required = static_cast<double>(options.com_margin);
    for (std::size_t s = 0; s < steps.size() && !out_.full(); ++s) {
      // The units whose load changes: the new ones and everything under them.
      std::vector<int> closure;
      for (int u : steps[s]) {
        path.active[u] = 1;
        if (!in_closure[u]) closure.push_back(u), in_closure[u] = 1;
      }
      for (std::size_t k = 0; k < closure.size(); ++k) {
        for (int e : units_[closure[k]].below) {
          const int l = edges_[e].lower;
          if (!in_closure[l]) closure.push_back(l), in_closure[l] = 1;
        }
      }
      for (int u : closure) in_closure[u] = 0;
      std::sort(closure.begin(), closure.end(), [&](int a, int c) {
        return units_[a].lo[2] != units_[c].lo[2] ? units_[a].lo[2] > units_[c].lo[2] : a < c;
      });
      for (int u : closure) Evaluate(u, path);
      const bool single = steps[s].size() == 1;
      const int placed = single ? steps[s][0] : -1;
      const std::string when = single ? " at step " + std::to_string(s) : " in the final stack";
      for (int u : closure) {
        if (reported[u] || out_.full()) continue;
        const double margin = path.margin[u];
        if (std::isnan(margin)) {
          reported[u] = 1;
          Add(At(u), "touches nothing below, so its load has no contact hull (com level)");
        } else if (margin < required - length_slack_) {
          reported[u] = 1;
          std::string message =
              "com_margin " + Num(margin) + " ticks below the order's " + Num(required) + when;
          if (placed >= 0 && placed != u) {
            Add(At(u), message + ", when", At(placed), " is placed");
          } else {
            Add(At(u), message);
          }
        }
      }
      if (!equilibrium) continue;
      // First the units under the new one's footprint, then all it loads, then the whole stack.
      std::vector<std::vector<int>> tiers;
      if (placed >= 0) {
        const Unit& p = units_[placed];
        std::vector<int> under;
        for (int u : closure) {
          const Unit& q = units_[u];
          if (std::min(p.hi[0], q.hi[0]) > std::max(p.lo[0], q.lo[0]) &&
              std::min(p.hi[1], q.hi[1]) > std::max(p.lo[1], q.lo[1])) {
            under.push_back(u);
          }
        }
        tiers.push_back(std::move(under));
      }
      tiers.push_back(closure);
      const std::vector<std::string> failed = equilibrium->Step(path.active, tiers, placed);
      if (failed.empty()) continue;
      std::string cases;
      for (const std::string& f : failed) cases += (cases.empty() ? "" : "; ") + f;
      const std::string message = "the stack is not in static equilibrium under " + cases;
      if (single) {
        Add(At(placed), message + when + ", when this unit is placed (later steps not checked)");
      } else {
        Add({Kind::kBin, bin_, 0}, message + when);
      }
      return;
    }
  }

  const Instance& in_;
  const std::vector<double>& masses_;
  std::size_t bin_;
  const PackedBin& packed_;
  const std::vector<Placement>& ps_;
  const CheckTolerances& tol_;
  ViolationSink& out_;
  StabilityCheckStats* stats_;
  std::vector<Unit> units_;
  std::vector<SupportEdge> edges_;
  std::vector<ContactRegion> regions_;
  std::vector<int> by_height_;  // by base height, highest first
  double length_slack_ = 0, mass_slack_ = 0;
};

class CountViolations : public ViolationSink {
 public:
  bool full() const override { return count > 0; }
  void Add(Violation) override { ++count; }
  int count = 0;
};

}  // namespace

bool StandsAloneInEmptyBin(const Instance& instance, const std::vector<double>& masses, int item) {
  const Dims& bin = instance.bin().size;
  const CheckTolerances unchecked{std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::infinity()};
  for (const Dims& d : CheckedOrientations(instance.items()[item])) {
    if (d[0] > bin[0] || d[1] > bin[1] || d[2] > bin[2]) continue;
    PackedBin alone;
    Placement p;
    p.item = item;
    p.size = d;
    alone.placements.push_back(p);
    CountViolations count;
    BinCheck(instance, masses, 0, alone, unchecked, count, nullptr).RunSteps();
    if (count.count == 0) return true;
  }
  return false;
}

void CheckBinStability(const Instance& instance, const std::vector<double>& masses, std::size_t bin,
                       const PackedBin& packed, const CheckTolerances& tolerances,
                       ViolationSink& out, StabilityCheckStats* stats) {
  if (packed.placements.empty()) return;
  BinCheck(instance, masses, bin, packed, tolerances, out, stats).Run();
}

}  // namespace jp
