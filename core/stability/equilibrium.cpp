#include "core/stability/equilibrium.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <optional>
#include <utility>

#include "core/stability/lp.h"

namespace jp {
namespace {

// The fixed side of a contact: the floor (z = 0) or a wall.
constexpr int kFixed = -1;

enum class ContactKind { kHorizontal, kSideX, kSideY };

// One contact rectangle between `first` and `second` (body indices, or kFixed). Its normal n is
// +z (horizontal: `first` below, `second` on top), +x or +y (side: `first` on the low side):
// the contact forces push `second` along +n and `first` along -n (action-reaction, one set of
// variables). Corner forces: at a horizontal contact each lies in the friction pyramid spanned by
// the generators n + mu d_j; at a side contact it is normal only.
struct Contact {
  int first = kFixed;
  int second = kFixed;
  ContactKind kind = ContactKind::kHorizontal;
  std::array<std::array<double, 3>, 4> corners{};  // ticks (exact in double: |v| <= 2^31)
};

using Vec3 = std::array<double, 3>;

Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Friction pyramid generators n + mu d_j, d_j at 360/kFrictionFacets degree steps starting on
// +x (so the pyramid reaches the full mu along +-x and +-y, the lateral load directions). With
// mu = 0 the single generator n.
std::vector<Vec3> FrictionGenerators(double friction) {
  if (friction <= 0) return {{0, 0, 1}};
  std::vector<Vec3> out;
  for (int j = 0; j < kFrictionFacets; ++j) {
    const double angle = 2 * std::numbers::pi * j / kFrictionFacets;
    double cx = std::cos(angle), cy = std::sin(angle);
    if (std::abs(cx) < 1e-12) cx = 0;
    if (std::abs(cy) < 1e-12) cy = 0;
    out.push_back({friction * cx, friction * cy, 1});
  }
  return out;
}

// The contact rectangle where `lower`'s top meets `upper`'s base, if it has positive area.
// With `inset` > 0 the corner forces act on the rectangle shrunk by `inset` (ticks) on every side,
// to its centre line along an axis narrower than 2 inset: forces on a part of the contact, a
// restriction (EquilibriumSettings::support_inset_per_height).
std::optional<Contact> HorizontalContact(const Box& lower, const Box& upper, double inset = 0) {
  if (upper.lo.z != lower.hi.z) return std::nullopt;
  const Length x0 = std::max(lower.lo.x, upper.lo.x), x1 = std::min(lower.hi.x, upper.hi.x);
  const Length y0 = std::max(lower.lo.y, upper.lo.y), y1 = std::min(lower.hi.y, upper.hi.y);
  if (x0 >= x1 || y0 >= y1) return std::nullopt;
  Contact c;
  c.kind = ContactKind::kHorizontal;
  const double z = static_cast<double>(upper.lo.z);
  auto shrink = [inset](Length lo, Length hi) {
    const double l = static_cast<double>(lo), h = static_cast<double>(hi);
    if (!(inset > 0)) return std::pair{l, h};
    if (h - l <= 2 * inset) return std::pair{0.5 * (l + h), 0.5 * (l + h)};
    return std::pair{l + inset, h - inset};
  };
  const auto [xa, xb] = shrink(x0, x1);
  const auto [ya, yb] = shrink(y0, y1);
  c.corners = {{{xa, ya, z}, {xb, ya, z}, {xa, yb, z}, {xb, yb, z}}};
  return c;
}

// The rectangle where `low`'s face at hi[axis] meets `high`'s face at lo[axis], axis 0 or 1.
std::optional<Contact> SideContact(const Box& low, const Box& high, int axis) {
  if (low.hi[axis] != high.lo[axis]) return std::nullopt;
  const int other = 1 - axis;
  const Length u0 = std::max(low.lo[other], high.lo[other]);
  const Length u1 = std::min(low.hi[other], high.hi[other]);
  const Length z0 = std::max(low.lo.z, high.lo.z), z1 = std::min(low.hi.z, high.hi.z);
  if (u0 >= u1 || z0 >= z1) return std::nullopt;
  Contact c;
  c.kind = axis == 0 ? ContactKind::kSideX : ContactKind::kSideY;
  const double at = static_cast<double>(low.hi[axis]);
  int k = 0;
  for (Length u : {u0, u1}) {
    for (Length z : {z0, z1}) {
      Vec3 p{};
      p[axis] = at;
      p[other] = static_cast<double>(u);
      p[2] = static_cast<double>(z);
      c.corners[k++] = p;
    }
  }
  return c;
}

// A body's contacts with the floor and (when settings.walls) the walls.
void FixedContacts(const Box& box, int index, const EquilibriumSettings& settings,
                   std::vector<Contact>& out) {
  if (box.lo.z == 0) {
    const Box floor =
        settings.deck ? *settings.deck : Box{{box.lo.x, box.lo.y, -1}, {box.hi.x, box.hi.y, 0}};
    if (std::optional<Contact> c = HorizontalContact(floor, box)) {  // none: off the deck
      c->first = kFixed;
      c->second = index;
      out.push_back(*c);
    }
  }
  if (!settings.walls) return;
  for (int axis = 0; axis < 2; ++axis) {
    // Walls as slabs just outside the bin, as tall as the box.
    Box lo_wall = box, hi_wall = box;
    if (axis == 0) {
      lo_wall.lo.x = -1, lo_wall.hi.x = 0;
      hi_wall.lo.x = settings.bin[0], hi_wall.hi.x = settings.bin[0] + 1;
    } else {
      lo_wall.lo.y = -1, lo_wall.hi.y = 0;
      hi_wall.lo.y = settings.bin[1], hi_wall.hi.y = settings.bin[1] + 1;
    }
    if (auto c = SideContact(lo_wall, box, axis)) {
      c->first = kFixed;
      c->second = index;
      out.push_back(*c);
    }
    if (auto c = SideContact(box, hi_wall, axis)) {
      c->first = index;
      c->second = kFixed;
      out.push_back(*c);
    }
  }
}

// Contacts between body `a` and body `b` (either order), appended to `out`; a box-on-box support
// contact inset by `inset_per_height` x the upper box's height.
void PairContacts(const Box& a, int ia, const Box& b, int ib, double inset_per_height,
                  std::vector<Contact>& out) {
  auto add = [&](std::optional<Contact> c, int first, int second) {
    if (!c) return;
    c->first = first;
    c->second = second;
    out.push_back(*c);
  };
  auto inset = [&](const Box& upper) {
    return inset_per_height * static_cast<double>(upper.hi.z - upper.lo.z);
  };
  add(HorizontalContact(a, b, inset(b)), ia, ib);
  add(HorizontalContact(b, a, inset(a)), ib, ia);
  for (int axis = 0; axis < 2; ++axis) {
    add(SideContact(a, b, axis), ia, ib);
    add(SideContact(b, a, axis), ib, ia);
  }
}

struct LoadCase {
  double lateral_x = 0, lateral_y = 0;  // in g
};

std::vector<LoadCase> LoadCases(const EquilibriumSettings& settings) {
  const double l = settings.lateral_g;
  if (l <= 0) return {LoadCase{}};
  // Gravity alone is the average of these four, so it needs no LP of its own.
  return {{l, 0}, {-l, 0}, {0, l}, {0, -l}};
}

// A contact's force on its `second` at each corner (kg weight, g = 1); `first` gets the opposite.
using ContactForces = std::array<Vec3, 4>;

// The corner-force generators of each contact kind, acting on the contact's `second`.
class ContactSet {
 public:
  explicit ContactSet(const EquilibriumSettings& settings)
      : horizontal_(FrictionGenerators(settings.friction)) {
    // Every other generator, those along +-x and +-y: a sub-cone of the pyramid.
    for (size_t j = 0; j < horizontal_.size(); j += 2) axial_.push_back(horizontal_[j]);
    // The square |fx|, |fy| <= mu fz: its corners n + mu (+-1, +-1) span a cone around the
    // pyramid (whose generators reach mu along the axes and mu / sqrt 2 on the diagonals).
    const double mu = std::max(settings.friction, 0.0);
    outer_ = mu > 0 ? std::vector<Vec3>{{mu, mu, 1}, {-mu, mu, 1}, {-mu, -mu, 1}, {mu, -mu, 1}}
                    : std::vector<Vec3>{{0, 0, 1}};
  }

  // The horizontal generators along +-x and +-y only (half of them): a restriction.
  const std::vector<Vec3>& axial() const { return axial_; }
  // Four generators whose cone contains the pyramid: a relaxation.
  const std::vector<Vec3>& outer() const { return outer_; }
  const std::vector<Vec3>& generators(ContactKind kind) const {
    return kind == ContactKind::kHorizontal ? horizontal_
           : kind == ContactKind::kSideX    ? side_x_
                                            : side_y_;
  }

 private:
  std::vector<Vec3> horizontal_, axial_, outer_;
  std::vector<Vec3> side_x_{{1, 0, 0}}, side_y_{{0, 1, 0}};
};

// A stack plus, optionally, one candidate body (index bodies.size()) and its contacts (ids from
// contacts.size() on), without copying the stack.
struct StackView {
  const std::vector<StackBody>& bodies;
  const std::vector<Contact>& contacts;
  const StackBody* extra_body = nullptr;
  const std::vector<Contact>* extra_contacts = nullptr;

  int body_count() const { return static_cast<int>(bodies.size()) + (extra_body ? 1 : 0); }
  int contact_count() const {
    return static_cast<int>(contacts.size() + (extra_contacts ? extra_contacts->size() : 0));
  }
  const StackBody& body(int i) const {
    return i < static_cast<int>(bodies.size()) ? bodies[i] : *extra_body;
  }
  const Contact& contact(int id) const {
    return id < static_cast<int>(contacts.size()) ? contacts[id]
                                                  : (*extra_contacts)[id - contacts.size()];
  }
};

// kFull: the formulation (friction pyramids, side contacts, 6 rows per body). kVertical: a
// restriction of it for gravity alone, normal forces at horizontal contacts only (no friction,
// no side forces), so only the z force and the x, y torque rows remain: 8 times fewer columns
// and half the rows. kAxial: kFull with the friction pyramid's generators along +-x and +-y
// only (half the columns; its cone is inside the pyramid's). Feasible in kVertical or kAxial
// implies feasible in kFull.
// kOuter: kFull with ContactSet::outer (a cone around the pyramid): infeasible in kOuter
// implies infeasible in kFull.
enum class Model { kVertical, kAxial, kFull, kOuter };

using Updates = std::vector<std::pair<int, ContactForces>>;  // contact id -> its forces

// Per load case and model, the bases of the last solved LPs by stable keys (columns by contact
// id and index in the contact, rows by body and equation): the next LP of that case and model
// starts from them (LpSolver::SetBasis), which saves most pivots since consecutive candidates'
// LPs share most bodies and contacts (the whole stack's LPs of consecutive candidates differ by
// the candidate alone: a tenth of the pivots). Hints only: they change the pivots, not the
// answers.
constexpr size_t kWarmStartBodies = 16;

struct BasisStore {
  static constexpr int kModels = 4;
  static constexpr int kColumnsPerContact = 4 * kFrictionFacets;
  mutable std::mutex mutex;
  std::vector<std::array<std::vector<signed char>, kModels>> columns, rows;  // [case][model]
  explicit BasisStore(std::size_t cases) : columns(cases), rows(cases) {}
  BasisStore(const BasisStore& other) {
    std::lock_guard lock(other.mutex);
    columns = other.columns;
    rows = other.rows;
  }
  BasisStore& operator=(const BasisStore&) = delete;
};

// One LP over the `active` bodies per listed load case (`cases` index `loads`), over the contacts
// `contact_ids` (those with neither end active are ignored). Contacts between active bodies or an
// active body and the floor/walls are variables (in kVertical, side contacts are held at 0); the
// others are held at `held(case, id)` (null: 0; the outside body's balance is untouched; the
// planners hold them at the last solution). Per listed case:
// the forces of every listed contact between active bodies or an active body and the
// floor/walls, or nullopt when infeasible (or when kVertical cannot apply: lateral load or
// horizontal held forces). The load cases differ in the right-hand side only, so the program is
// built once and each case after the first starts from the previous case's basis (LpSolver).
// With `stop_on_infeasible` the cases after an infeasible one are not solved (nullopt).
//
// Scaling (docs/stability.md): every body's force rows are divided by its weight and its torque
// rows (about its own centre) by weight x half its largest extent, and each contact's columns are
// in units of the weight of the body it holds, so the rows and columns are O(1) whatever the
// ticks (up to 2^30) and the mass ratios. CLP's primal tolerance (1e-7) on these rows is then the
// feasibility tolerance: per body, a residual force of at most ~1e-7 of its weight and a residual
// torque of ~1e-7 of its weight x its size.
template <typename Held>
std::vector<std::optional<Updates>> SolveCases(
    const StackView& view, const std::vector<int>& active, const std::vector<int>& contact_ids,
    const ContactSet& set, const std::vector<LoadCase>& loads, const std::vector<int>& cases,
    Model model, const Held& held, bool stop_on_infeasible, StabilityStats* stats,
    BasisStore* store = nullptr) {
  std::vector<std::optional<Updates>> out(cases.size());
  if (cases.empty()) return out;
  const auto start = std::chrono::steady_clock::now();
  const bool vertical = model == Model::kVertical;
  if (vertical) {
    for (int c : cases) {
      if (loads[c].lateral_x != 0 || loads[c].lateral_y != 0) return out;
    }
  }
  // Rows per body: kFull Fx Fy Fz Tx Ty Tz; kVertical Fz Tx Ty (row_in_block[axis] or -1).
  static constexpr std::array<int, 6> kFullRows{0, 1, 2, 3, 4, 5};
  static constexpr std::array<int, 6> kVerticalRows{-1, -1, 0, 1, 2, -1};
  const std::array<int, 6>& row_in_block = vertical ? kVerticalRows : kFullRows;
  const int block = vertical ? 3 : 6;
  static const std::vector<Vec3> kNormalOnly{{0, 0, 1}};

  std::vector<int> slot(view.body_count(), -1);  // index into `active`
  for (size_t k = 0; k < active.size(); ++k) slot[active[k]] = static_cast<int>(k);

  LinearProgram lp;
  // Per listed case and active body, the 6 balance equations' right-hand sides (scaled).
  std::vector<std::vector<std::array<double, 6>>> rhs(
      cases.size(), std::vector<std::array<double, 6>>(active.size()));
  std::vector<double> force_scale(active.size()), torque_scale(active.size());
  std::vector<Vec3> centre(active.size());
  for (size_t k = 0; k < active.size(); ++k) {
    const StackBody& b = view.body(active[k]);
    double half = 0;
    for (int a = 0; a < 3; ++a) {
      centre[k][a] = 0.5 * (static_cast<double>(b.box.lo[a]) + static_cast<double>(b.box.hi[a]));
      half = std::max(half, 0.5 * static_cast<double>(b.box.hi[a] - b.box.lo[a]));
    }
    force_scale[k] = 1.0 / b.mass;
    torque_scale[k] = 1.0 / (b.mass * std::max(half, 0.5));
    // The contact forces balance the weight (-z, g = 1) and the inertial load:
    // sum F = m (-lx, -ly, 1); the torques of both about the centre of mass vanish.
    for (size_t c = 0; c < cases.size(); ++c) {
      const LoadCase& load = loads[cases[c]];
      rhs[c][k] = {-load.lateral_x, -load.lateral_y, 1, 0, 0, 0};
    }
  }

  struct Variable {
    int contact;
    int first_col;  // -1: not modelled (its forces are 0)
    double unit;
    const std::vector<Vec3>* generators;
  };
  std::vector<Variable> variables;
  std::vector<std::int64_t> column_keys, row_keys;  // for `store`
  std::vector<const ContactForces*> held_forces(cases.size());
  for (int id : contact_ids) {
    const Contact& c = view.contact(id);
    const bool first_in = c.first == kFixed || slot[c.first] >= 0;
    const bool second_in = c.second == kFixed || slot[c.second] >= 0;
    if (!first_in && !second_in) continue;
    const bool both_in = first_in && second_in;
    const bool modelled = !vertical || c.kind == ContactKind::kHorizontal;
    const bool variable = modelled && both_in;
    bool any_held = false;
    for (size_t k = 0; k < cases.size(); ++k) {
      held_forces[k] = both_in || variable ? nullptr : held(cases[k], id);
      any_held = any_held || held_forces[k] != nullptr;
    }
    if (both_in && !modelled) variables.push_back({id, -1, 0, nullptr});
    if (!variable && !any_held) continue;  // 0
    const bool horizontal = c.kind == ContactKind::kHorizontal;
    const std::vector<Vec3>& gens = vertical                               ? kNormalOnly
                                    : model == Model::kAxial && horizontal ? set.axial()
                                    : model == Model::kOuter && horizontal ? set.outer()
                                                                           : set.generators(c.kind);
    // Column unit: the weight of the body the contact holds (or of the body at a high wall).
    const double unit = view.body(c.second != kFixed ? c.second : c.first).mass;
    int first_col = -1;
    if (variable) {
      first_col = static_cast<int>(lp.col_lo.size());
      for (size_t j = 0; j < 4 * gens.size(); ++j) {
        lp.AddColumn(0, kLpInfinity, 1);
        column_keys.push_back(static_cast<std::int64_t>(id) * BasisStore::kColumnsPerContact +
                              static_cast<std::int64_t>(j));
      }
      if (both_in) variables.push_back({id, first_col, unit, &gens});
    }
    for (int end = 0; end < 2; ++end) {
      const int body = end == 0 ? c.first : c.second;
      if (body == kFixed || slot[body] < 0) continue;
      const int k = slot[body];
      const double sign = end == 0 ? -1 : 1;  // `first` gets -n, `second` +n
      for (int corner = 0; corner < 4; ++corner) {
        Vec3 r;
        for (int a = 0; a < 3; ++a) r[a] = c.corners[corner][a] - centre[k][a];
        auto scaled = [&](const Vec3& f, int a) {
          return a < 3 ? f[a] * force_scale[k] : Cross(r, f)[a - 3] * torque_scale[k];
        };
        if (variable) {
          for (size_t j = 0; j < gens.size(); ++j) {
            Vec3 f;
            for (int a = 0; a < 3; ++a) f[a] = sign * gens[j][a];
            const int col =
                first_col + corner * static_cast<int>(gens.size()) + static_cast<int>(j);
            for (int a = 0; a < 6; ++a) {
              const double e = scaled(f, a);
              if (e == 0 || row_in_block[a] < 0) continue;  // zero by construction in kVertical
              lp.Set(block * k + row_in_block[a], col, unit * e);
            }
          }
        } else {
          for (size_t m = 0; m < cases.size(); ++m) {
            if (held_forces[m] == nullptr) continue;
            Vec3 f;
            for (int a = 0; a < 3; ++a) f[a] = sign * (*held_forces[m])[corner][a];
            for (int a = 0; a < 6; ++a) rhs[m][k][a] -= scaled(f, a);
          }
        }
      }
    }
  }
  // kVertical drops rows: only right for a case whose held forces leave nothing in them.
  std::vector<char> applies(cases.size(), 1);
  for (size_t m = 0; m < cases.size(); ++m) {
    for (size_t k = 0; k < active.size(); ++k) {
      for (int a = 0; a < 6; ++a) {
        if (row_in_block[a] < 0 && std::abs(rhs[m][k][a]) > 1e-9) applies[m] = 0;
      }
    }
  }
  std::vector<double> row_rhs;
  row_rhs.reserve(block * active.size());
  auto fill_rhs = [&](size_t m) {
    row_rhs.clear();
    for (size_t k = 0; k < active.size(); ++k) {
      for (int a = 0; a < 6; ++a) {
        if (row_in_block[a] >= 0) row_rhs.push_back(rhs[m][k][a]);
      }
    }
  };
  fill_rhs(0);
  for (double v : row_rhs) lp.AddRow(v, v);
  for (size_t k = 0; k < active.size(); ++k) {
    for (int a = 0; a < 6; ++a) {
      if (row_in_block[a] >= 0) row_keys.push_back(static_cast<std::int64_t>(active[k]) * 6 + a);
    }
  }
  std::optional<LpSolver> solver;
  // Small programs solve faster from the slack basis than a stored basis is mapped and
  // factorised.
  const bool warm = store != nullptr && active.size() >= kWarmStartBodies;
  std::vector<signed char> column_status, row_status;
  // From the store, case `load`'s last basis for this model, if it has one.
  auto warm_start = [&](int load) {
    std::lock_guard lock(store->mutex);
    const std::vector<signed char>& columns = store->columns[load][static_cast<int>(model)];
    const std::vector<signed char>& rows = store->rows[load][static_cast<int>(model)];
    if (columns.empty()) return;
    column_status.assign(column_keys.size(), kLpNoStatus);
    row_status.assign(row_keys.size(), kLpNoStatus);
    for (size_t j = 0; j < column_keys.size(); ++j) {
      if (column_keys[j] < static_cast<std::int64_t>(columns.size())) {
        column_status[j] = columns[column_keys[j]];
      }
    }
    for (size_t r = 0; r < row_keys.size(); ++r) {
      if (row_keys[r] < static_cast<std::int64_t>(rows.size())) row_status[r] = rows[row_keys[r]];
    }
    solver->SetBasis(column_status, row_status);
  };
  auto keep_basis = [&](int load) {
    solver->Basis(column_status, row_status);
    std::lock_guard lock(store->mutex);
    std::vector<signed char>& columns = store->columns[load][static_cast<int>(model)];
    std::vector<signed char>& rows = store->rows[load][static_cast<int>(model)];
    for (size_t j = 0; j < column_keys.size(); ++j) {
      if (column_keys[j] >= static_cast<std::int64_t>(columns.size())) {
        columns.resize(column_keys[j] + 1 + BasisStore::kColumnsPerContact * 64, kLpNoStatus);
      }
      columns[column_keys[j]] = column_status[j];
    }
    for (size_t r = 0; r < row_keys.size(); ++r) {
      if (row_keys[r] >= static_cast<std::int64_t>(rows.size())) {
        rows.resize(row_keys[r] + 1 + 6 * 64, kLpNoStatus);
      }
      rows[row_keys[r]] = row_status[r];
    }
  };

  for (size_t m = 0; m < cases.size(); ++m) {
    if (!applies[m]) {
      if (stop_on_infeasible) break;
      continue;
    }
    if (!solver) solver.emplace(lp);
    if (m > 0) {  // the program was built with case 0's
      fill_rhs(m);
      solver->SetRowBounds(row_rhs, row_rhs);
    }
    if (warm) warm_start(cases[m]);
    const LpResult result = solver->Solve();
    if (warm && result.feasible) keep_basis(cases[m]);
    if (stats != nullptr) stats->lp_solves += 1;
    if (!result.feasible) {
      if (stop_on_infeasible) break;
      continue;
    }
    Updates& forces_out = out[m].emplace();
    forces_out.reserve(variables.size());
    for (const Variable& v : variables) {
      ContactForces forces{};
      if (v.first_col >= 0) {
        const std::vector<Vec3>& gens = *v.generators;
        for (int corner = 0; corner < 4; ++corner) {
          for (size_t j = 0; j < gens.size(); ++j) {
            const double x = v.unit * result.x[v.first_col + corner * gens.size() + j];
            for (int a = 0; a < 3; ++a) forces[corner][a] += x * gens[j][a];
          }
        }
      }
      forces_out.emplace_back(v.contact, forces);
    }
  }
  if (stats != nullptr) {
    stats->lp_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return out;
}

std::vector<int> Iota(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

const ContactForces* NoneHeld(int, int) { return nullptr; }

// The whole stack for the listed load cases, no held forces: under gravity alone kVertical
// first (its "yes" is final), then if `outer_first` kOuter (its "no" is final), then kFull. Stops
// at the first infeasible case.
std::vector<std::optional<Updates>> SolveWhole(const StackView& view, const ContactSet& set,
                                               const std::vector<LoadCase>& loads,
                                               const std::vector<int>& cases, bool outer_first,
                                               StabilityStats* stats, BasisStore* store = nullptr) {
  const std::vector<int> bodies = Iota(view.body_count()), contacts = Iota(view.contact_count());
  if (cases.size() == 1 && loads[cases[0]].lateral_x == 0 && loads[cases[0]].lateral_y == 0) {
    auto vertical = SolveCases(view, bodies, contacts, set, loads, cases, Model::kVertical,
                               NoneHeld, true, stats, store);
    if (vertical[0]) return vertical;
  }
  // When most whole-stack solves refuse (Admits' last resort): the cone around the pyramid
  // first, half the columns.
  if (outer_first) {
    for (const auto& outer : SolveCases(view, bodies, contacts, set, loads, cases, Model::kOuter,
                                        NoneHeld, true, stats, store)) {
      if (!outer) return std::vector<std::optional<Updates>>(cases.size());
    }
  }
  return SolveCases(view, bodies, contacts, set, loads, cases, Model::kFull, NoneHeld, true, stats,
                    store);
}

// The widenings of the candidate's footprint (x its larger side) whose parts of its
// down-closure Admits tries before the closure: the column below it, then a prism half a side
// wider all round (measured on tall pallets at lateral_g 0.2: the column alone is often too
// tight, the closure often several times larger).
constexpr std::array<double, 2> kWidenings{0, 0.5};

// A necessary condition, with no LP, for the listed load cases of a stack with a lateral load:
// the tipping of a free column (height > width / lateral_g), in the terms of the stack.
//
// Fix a plane z0 and a load case along +x (the others alike). A *group* is a set of bodies whose
// forces from outside are support forces in the plane z0 (from the floor, or bodies below z0)
// and side pushes (normal only): some bodies based at z0 and everything resting on them,
// transitively. Balancing a group's torque about a horizontal axis in that plane, the centre of
// pressure of its supports lies at x = (sum m (cx + lx (cz - z0)) + P) / M, where P is the
// torque of the side pushes along x about that axis (a push along y has none; a push s at height
// zs >= z0 gives s (zs - z0)); it must not exceed the largest x of the group's supports, hi. So a
// group needs net help h >= d = sum m (cx + lx (cz - z0)) - M hi from pushes along -x. A push
// between two touching groups helps the one behind exactly as much as it hurts the one in front
// (same point, same axis). Hence for a set X of groups such that every body touching a face of X
// that looks along +x is in X ("bracer-closed"), the sum of d over X is at most 0 (its help can
// only come from inside). If it is positive, no forces balance X, nor the whole stack.
//
// Per load case and `base` body (the candidate's down-closure, z0 its base): X grows from the
// base's group by the bodies resting on its bodies, holding them up, or touching a face that
// looks along the load; one based elsewhere (or a wall) makes the bound not apply. Returns the
// first load case (of `cases`) so refused, or -1. The slack (relative to X's weight x size) keeps
// every answer the LP's tolerance would accept.
int TippingBound(const StackView& view, const std::vector<std::vector<int>>& incident,
                 int first_new, const std::vector<int>& bases, const std::vector<LoadCase>& loads,
                 const std::vector<int>& cases) {
  constexpr double kSlack = 1e-6;
  constexpr size_t kMaxMembers = 256;  // beyond: not worth it, leave it to the LPs
  const int n = view.body_count();
  const int index = n - 1;  // the candidate
  auto contacts_of = [&](int body, auto&& visit) {
    if (body == index) {
      for (int id = first_new; id < view.contact_count(); ++id) visit(id);
    } else {
      for (int id : incident[body]) visit(id);
      // The candidate's contacts with `body` are not in `incident` yet.
      for (int id = first_new; id < view.contact_count(); ++id) {
        const Contact& c = view.contact(id);
        if (c.first == body || c.second == body) visit(id);
      }
    }
  };
  std::vector<int> stamp(n, -1);  // == `set`: in the current X
  std::vector<int> parent(n);     // union-find of X's groups
  auto root = [&](int b) {
    while (parent[b] != b) b = parent[b] = parent[parent[b]];
    return b;
  };
  std::vector<int> members;
  struct Group {
    double mass = 0, moment = 0;  // moment: sum m (c + lateral (cz - z0)) along the axis
    double support_lo = kLpInfinity, support_hi = -kLpInfinity;
  };
  std::vector<Group> groups(n);
  int set = 0;
  std::vector<int> settled(n, -1);  // == case_stamp: its X was that of a base tried before
  int case_stamp = 0;
  for (int k : cases) {
    const LoadCase& load = loads[k];
    const int axis = load.lateral_x != 0 ? 0 : 1;
    const double lateral = axis == 0 ? load.lateral_x : load.lateral_y;
    if (lateral == 0) continue;
    // A side contact whose `first` is in X, `second` outside, could push X along -axis.
    const bool bracing_first_in_x = lateral > 0;
    ++case_stamp;
    for (int base : bases) {
      if (settled[base] == case_stamp) continue;
      ++set;
      const Length z0 = view.body(base).box.lo.z;
      members.clear();
      auto join = [&](int body) {
        if (stamp[body] == set) return;
        stamp[body] = set;
        parent[body] = body;
        members.push_back(body);
      };
      auto unite = [&](int a, int b) { parent[root(a)] = root(b); };
      join(base);
      bool applies = true;
      for (size_t next = 0; applies && next < members.size(); ++next) {
        if (members.size() > kMaxMembers) {
          applies = false;
          break;
        }
        const int m = members[next];
        const bool at_plane = view.body(m).box.lo.z == z0;
        contacts_of(m, [&](int id) {
          if (!applies) return;
          const Contact& c = view.contact(id);
          const int other = c.first == m ? c.second : c.first;
          const bool inside = other != kFixed && stamp[other] == set;
          if (c.kind == ContactKind::kHorizontal) {
            if (c.first == m) {  // rests on m: in m's group
              join(other);
              unite(other, m);
            } else if (!at_plane) {  // m is held up above z0: by its group
              if (!inside && (other == kFixed || view.body(other).box.lo.z != z0)) {
                applies = false;
                return;
              }
              join(other);
              unite(m, other);
            }
            return;
          }
          if ((c.kind == ContactKind::kSideX) != (axis == 0)) return;  // no torque about it
          if ((c.first == m) != bracing_first_in_x || inside) return;  // a harmful push
          if (other == kFixed || view.body(other).box.lo.z != z0) {
            applies = false;  // a wall, or a body based elsewhere, may brace X
            return;
          }
          join(other);
        });
      }
      if (!applies) continue;
      double total_d = 0, total_mass = 0, extent = 0;
      for (int m : members) groups[m] = Group{};
      for (int m : members) {
        const Box& b = view.body(m).box;
        const double w = view.body(m).mass;
        Group& g = groups[root(m)];
        const double c = 0.5 * (static_cast<double>(b.lo[axis]) + static_cast<double>(b.hi[axis]));
        const double cz = 0.5 * (static_cast<double>(b.lo.z) + static_cast<double>(b.hi.z));
        g.mass += w;
        g.moment += w * (c + lateral * (cz - static_cast<double>(z0)));
        total_mass += w;
        extent = std::max({extent, static_cast<double>(b.hi.z - z0),
                           static_cast<double>(b.hi[axis] - b.lo[axis])});
        if (b.lo.z != z0) continue;
        contacts_of(m, [&](int id) {
          const Contact& ct = view.contact(id);
          if (ct.kind != ContactKind::kHorizontal || ct.second != m) return;
          for (const auto& p : ct.corners) {
            g.support_lo = std::min(g.support_lo, p[axis]);
            g.support_hi = std::max(g.support_hi, p[axis]);
          }
        });
      }
      bool supported = true;
      for (int m : members) {
        if (root(m) != m) continue;
        const Group& g = groups[m];
        if (g.support_lo > g.support_hi) supported = false;  // floats: not this bound's business
        total_d +=
            lateral > 0 ? g.moment - g.mass * g.support_hi : g.mass * g.support_lo - g.moment;
      }
      if (supported && total_d > kSlack * total_mass * extent) return k;
      // A base in the base's group at z0 grows the same X (the group's edges, resting on and
      // holding up, are followed both ways), so it has the same sum: not refused either.
      for (int m : members) {
        if (root(m) == root(base) && view.body(m).box.lo.z == z0) settled[m] = case_stamp;
      }
    }
  }
  return -1;
}

// Body `index`'s contacts with the floor, the walls and the bodies before it.
std::vector<Contact> ContactsOf(const std::vector<StackBody>& before, const Box& box,
                                const EquilibriumSettings& settings) {
  const int index = static_cast<int>(before.size());
  std::vector<Contact> out;
  FixedContacts(box, index, settings, out);
  for (int i = 0; i < index; ++i) {
    PairContacts(before[i].box, i, box, index, settings.support_inset_per_height, out);
  }
  return out;
}

}  // namespace

bool StackInEquilibrium(const std::vector<StackBody>& bodies, const EquilibriumSettings& settings,
                        StabilityStats* stats) {
  if (bodies.empty()) return true;
  const ContactSet set(settings);
  std::vector<Contact> contacts;
  for (size_t i = 0; i < bodies.size(); ++i) {
    FixedContacts(bodies[i].box, static_cast<int>(i), settings, contacts);
    for (size_t j = i + 1; j < bodies.size(); ++j) {
      PairContacts(bodies[i].box, static_cast<int>(i), bodies[j].box, static_cast<int>(j),
                   settings.support_inset_per_height, contacts);
    }
  }
  const StackView view{bodies, contacts};
  const std::vector<LoadCase> loads = LoadCases(settings);
  for (const auto& forces :
       SolveWhole(view, set, loads, Iota(static_cast<int>(loads.size())), false, stats)) {
    if (!forces) return false;
  }
  return true;
}

namespace {
// A vector guarded by its own mutex, copyable (under the source's lock), for the memos that
// concurrent const Admits calls share.
template <class T>
struct Guarded {
  mutable std::mutex mutex;
  std::vector<T> items;
  Guarded() = default;
  Guarded(const Guarded& other) {
    std::lock_guard lock(other.mutex);
    items = other.items;
  }
  Guarded& operator=(const Guarded&) = delete;
};
}  // namespace

// The stack, its contacts, and per load case the forces of its last accepted solution.
struct StackEquilibrium::State {
  struct Admitted {  // a candidate Admits accepted, with what Add needs to commit it
    StackBody body;
    std::vector<Contact> contacts;  // its contacts (ids from the stack's contact count on)
    std::vector<Updates> updates;   // per load case
  };
  // The last few admitted candidates (planners ask for several before adding one); guarded so
  // that concurrent Admits on one object stay safe.
  struct Cache : Guarded<Admitted> {
    static constexpr size_t kSize = 8;
  };
  // The candidates refused since the last Add: the same stack and candidate (box and mass) get
  // the same answer, and a first-fit planner asks it again for every later unit of the same
  // item while this bin stays as it is (it tries every open bin before opening one).
  struct Refusals : Guarded<StackBody> {
    static constexpr size_t kSize = 4096;  // then forgotten, to bound the memory
    bool Has(const StackBody& b) const {
      std::lock_guard lock(mutex);
      return std::any_of(items.begin(), items.end(),
                         [&](const StackBody& r) { return r.box == b.box && r.mass == b.mass; });
    }
    void Insert(const StackBody& b) {
      std::lock_guard lock(mutex);
      if (items.size() >= kSize) items.clear();
      items.push_back(b);
    }
  };

  explicit State(EquilibriumSettings s)
      : settings(s), set(s), cases(LoadCases(s)), bases(cases.size()) {
    solution.resize(cases.size());
  }
  State(const State& o)
      : settings(o.settings),
        set(o.set),
        cases(o.cases),
        bodies(o.bodies),
        contacts(o.contacts),
        incident(o.incident),
        solution(o.solution),
        solved(o.solved),
        cache(o.cache),
        refusals(o.refusals),
        bases(o.bases),
        last_refusal(o.last_refusal.load()),
        closure_refused(o.closure_refused.load()) {}

  EquilibriumSettings settings;
  ContactSet set;
  std::vector<LoadCase> cases;
  std::vector<StackBody> bodies;
  std::vector<Contact> contacts;
  std::vector<std::vector<int>> incident;  // per body, its contact ids
  // Per load case and contact, its forces; valid only while `solved`.
  std::vector<std::vector<ContactForces>> solution;
  bool solved = true;  // false after Add of a body Admits did not accept (solve whole)
  mutable Cache cache;
  mutable Refusals refusals;
  mutable BasisStore bases;
  mutable std::atomic<int> last_refusal{0};  // a load case; only orders the cases tried
  // The closure stage last refused (rather than admitted); only orders the stages tried.
  mutable std::atomic<bool> closure_refused{false};
};

StackEquilibrium::StackEquilibrium(EquilibriumSettings settings)
    : state_(std::make_unique<State>(settings)) {}
StackEquilibrium::~StackEquilibrium() = default;
StackEquilibrium::StackEquilibrium(StackEquilibrium&&) noexcept = default;
StackEquilibrium& StackEquilibrium::operator=(StackEquilibrium&&) noexcept = default;
StackEquilibrium::StackEquilibrium(const StackEquilibrium& other)
    : state_(std::make_unique<State>(*other.state_)) {}
StackEquilibrium& StackEquilibrium::operator=(const StackEquilibrium& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}

// Admits tries, cheapest first, for the load cases still open (each step's "yes" is final for a
// case, as is a relaxation's "no" for the answer): under gravity alone the column below it
// (bodies of its down-closure under its footprint) with the rest held in kVertical; the column,
// then the prism half a side wider (kWidenings), held, in kAxial; its down-closure held in
// kAxial; and at last the whole stack (kVertical under gravity alone, kOuter as a relaxation,
// kFull). Under a lateral load, after a refusal, the whole stack's kOuter goes before the
// restrictions. A stage's LPs for the open cases are one program with one right-hand side per
// case (SolveCases); those of 16 bodies or more, the whole stack's included, start from the bases
// of the last ones of their model (BasisStore). The load case that refused last is tried first.
// (Relaxations of a part of the stack with its outside contacts free do not pay: the candidate
// alone never refused a candidate that passed the com level in the planners' runs, and its
// down-closure refused 3 % of the candidates it was asked about, at a third of the LP time of
// the cartons bench at lateral_g 0.2; the warm-started whole stack's kOuter refuses them.)
bool StackEquilibrium::Admits(const StackBody& candidate, StabilityStats* stats) const {
  if (state_->refusals.Has(candidate)) return false;
  if (Decide(candidate, stats)) return true;
  state_->refusals.Insert(candidate);
  return false;
}

bool StackEquilibrium::Decide(const StackBody& candidate, StabilityStats* stats) const {
  const State& s = *state_;
  const int index = static_cast<int>(s.bodies.size());
  State::Admitted admitted{candidate, ContactsOf(s.bodies, candidate.box, s.settings), {}};
  const StackView view{s.bodies, s.contacts, &candidate, &admitted.contacts};
  const int first_new = static_cast<int>(s.contacts.size());

  // The candidate's down-closure: it and every body it rests on, transitively (nothing is above
  // the candidate, so the rest of the stack only feels it through these bodies), with the
  // contacts they touch; and the part of it under the candidate's footprint.
  std::vector<int> closure{index};
  std::vector<int> closure_contacts;
  std::vector<char> in_closure(index + 1, 0), listed(view.contact_count(), 0);
  in_closure[index] = 1;
  for (size_t next = 0; next < closure.size(); ++next) {
    const int body = closure[next];
    auto visit = [&](int id) {
      if (!listed[id]) {
        listed[id] = 1;
        closure_contacts.push_back(id);
      }
      const Contact& c = view.contact(id);
      if (c.kind == ContactKind::kHorizontal && c.second == body && c.first != kFixed &&
          !in_closure[c.first]) {
        in_closure[c.first] = 1;
        closure.push_back(c.first);
      }
    };
    if (body == index) {
      for (int id = first_new; id < view.contact_count(); ++id) visit(id);
    } else {
      for (int id : s.incident[body]) visit(id);
    }
  }
  if (s.settings.bound_only) {  // screening: the necessary condition alone
    return TippingBound(view, s.incident, first_new, closure, s.cases,
                        Iota(static_cast<int>(s.cases.size()))) < 0;
  }
  // The parts of the closure under the candidate's footprint widened by `widen` x its larger
  // side (0: the column below it), with their contacts; each larger than the one before and
  // smaller than the closure, else left out.
  struct Part {
    std::vector<int> bodies, contacts;
  };
  std::vector<Part> parts;
  std::vector<char> in_part(index + 1, 0);
  const Length side =
      std::max(candidate.box.hi.x - candidate.box.lo.x, candidate.box.hi.y - candidate.box.lo.y);
  for (double widen : kWidenings) {
    const Length w = static_cast<Length>(widen * static_cast<double>(side));
    Box prism = candidate.box;
    prism.lo.x -= w, prism.lo.y -= w, prism.hi.x += w, prism.hi.y += w;
    Part part;
    for (int b : closure) {
      if (b == index || FootprintOverlap(s.bodies[b].box, prism) > 0) part.bodies.push_back(b);
    }
    if ((!parts.empty() && part.bodies.size() <= parts.back().bodies.size()) ||
        part.bodies.size() >= closure.size()) {
      continue;
    }
    std::fill(in_part.begin(), in_part.end(), 0);
    for (int b : part.bodies) in_part[b] = 1;
    for (int id : closure_contacts) {
      const Contact& c = view.contact(id);
      if ((c.first != kFixed && in_part[c.first]) || (c.second != kFixed && in_part[c.second])) {
        part.contacts.push_back(id);
      }
    }
    parts.push_back(std::move(part));
  }

  // Stage by stage, the load cases still open (each case's answer is as if asked alone).
  const int case_count = static_cast<int>(s.cases.size());
  std::vector<std::optional<Updates>> found(case_count);
  std::vector<int> open = Iota(case_count);
  // The load case that refused last goes first: refusals stop at the first infeasible case.
  const int last_refusal = s.last_refusal.load(std::memory_order_relaxed);
  std::stable_partition(open.begin(), open.end(), [&](int c) { return c == last_refusal; });
  // A lateral load: refuse a stack that the tipping bound already shows cannot balance.
  if (s.cases.size() > 1 || s.cases[0].lateral_x != 0 || s.cases[0].lateral_y != 0) {
    const int refused = TippingBound(view, s.incident, first_new, closure, s.cases, open);
    if (refused >= 0) {
      s.last_refusal.store(refused, std::memory_order_relaxed);
      return false;
    }
  }
  auto held = [&](int load, int id) -> const ContactForces* {
    return id < first_new ? &s.solution[load][id] : nullptr;
  };
  // A restriction: its feasible cases are settled.
  auto restricted = [&](const std::vector<int>& bodies, const std::vector<int>& contacts,
                        Model model) {
    if (open.empty()) return;
    auto results = SolveCases(view, bodies, contacts, s.set, s.cases, open, model, held, false,
                              stats, &s.bases);
    std::vector<int> still;
    for (size_t m = 0; m < open.size(); ++m) {
      if (results[m]) {
        found[open[m]] = std::move(results[m]);
      } else {
        still.push_back(open[m]);
      }
    }
    open = std::move(still);
  };

  bool outer_done = false;  // the whole stack's outer cone found feasible for every open case
  if (s.solved) {
    const bool gravity_only =
        case_count == 1 && s.cases[0].lateral_x == 0 && s.cases[0].lateral_y == 0;
    // The restrictions and the relaxation in the order that settled the last candidate that got
    // this far: a planner's bin refuses many candidates in a row, or admits them. After a
    // refusal, under a lateral load, the whole stack's outer cone goes first.
    const bool refused_last = s.closure_refused.load(std::memory_order_relaxed);
    auto restrictions = [&] {
      if (gravity_only) {  // the smallest part, vertical only
        restricted(parts.empty() ? closure : parts[0].bodies,
                   parts.empty() ? closure_contacts : parts[0].contacts, Model::kVertical);
      }
      for (const Part& part : parts) restricted(part.bodies, part.contacts, Model::kAxial);
      restricted(closure, closure_contacts, Model::kAxial);
    };
    if (!refused_last) restrictions();
    if (refused_last && !gravity_only && !open.empty()) {
      outer_done = true;
      const auto outer =
          SolveCases(view, Iota(view.body_count()), Iota(view.contact_count()), s.set, s.cases,
                     open, Model::kOuter, NoneHeld, true, stats, &s.bases);
      for (size_t m = 0; m < open.size(); ++m) {
        if (!outer[m]) {
          s.last_refusal.store(open[m], std::memory_order_relaxed);
          return false;
        }
      }
    }
    if (refused_last) restrictions();
    if (open.empty()) s.closure_refused.store(false, std::memory_order_relaxed);
  }
  if (!open.empty()) {
    auto whole = SolveWhole(view, s.set, s.cases, open, !outer_done, stats, &s.bases);
    for (size_t m = 0; m < open.size(); ++m) {
      if (!whole[m]) {
        s.last_refusal.store(open[m], std::memory_order_relaxed);
        s.closure_refused.store(true, std::memory_order_relaxed);
        return false;
      }
      found[open[m]] = std::move(whole[m]);
    }
  }
  for (auto& f : found) admitted.updates.push_back(std::move(*f));

  std::lock_guard lock(s.cache.mutex);
  std::vector<State::Admitted>& entries = s.cache.items;
  if (entries.size() >= State::Cache::kSize) entries.erase(entries.begin());
  entries.push_back(std::move(admitted));
  return true;
}

void StackEquilibrium::Add(const StackBody& body) {
  State& s = *state_;
  std::optional<State::Admitted> admitted;
  {
    std::lock_guard lock(s.cache.mutex);
    for (State::Admitted& e : s.cache.items) {
      if (e.body.box == body.box && e.body.mass == body.mass) admitted = std::move(e);
    }
    s.cache.items.clear();  // they were asked of the stack without `body`
  }
  {
    std::lock_guard lock(s.refusals.mutex);
    s.refusals.items.clear();  // so were these
  }
  std::vector<Contact> contacts =
      admitted ? std::move(admitted->contacts) : ContactsOf(s.bodies, body.box, s.settings);
  s.bodies.push_back(body);
  s.incident.emplace_back();
  for (Contact& c : contacts) {
    const int id = static_cast<int>(s.contacts.size());
    for (int end : {c.first, c.second}) {
      if (end != kFixed) s.incident[end].push_back(id);
    }
    s.contacts.push_back(c);
  }
  if (s.settings.bound_only) return;  // no forces kept
  for (size_t load = 0; load < s.cases.size(); ++load) {
    s.solution[load].resize(s.contacts.size(), ContactForces{});
    if (!admitted) continue;
    for (const auto& [id, forces] : admitted->updates[load]) s.solution[load][id] = forces;
  }
  // An admitted body's updates complete the solution (all of it if it was solved whole); any
  // other body leaves none, and the next Admits solves the whole stack.
  s.solved = admitted.has_value();
}

}  // namespace jp
