#include "core/stability/equilibrium.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <numbers>
#include <optional>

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
std::optional<Contact> HorizontalContact(const Box& lower, const Box& upper) {
  if (upper.lo.z != lower.hi.z) return std::nullopt;
  const Length x0 = std::max(lower.lo.x, upper.lo.x), x1 = std::min(lower.hi.x, upper.hi.x);
  const Length y0 = std::max(lower.lo.y, upper.lo.y), y1 = std::min(lower.hi.y, upper.hi.y);
  if (x0 >= x1 || y0 >= y1) return std::nullopt;
  Contact c;
  c.kind = ContactKind::kHorizontal;
  const double z = static_cast<double>(upper.lo.z);
  c.corners = {{{double(x0), double(y0), z},
                {double(x1), double(y0), z},
                {double(x0), double(y1), z},
                {double(x1), double(y1), z}}};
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
    Box floor{{box.lo.x, box.lo.y, -1}, {box.hi.x, box.hi.y, 0}};
    Contact c = *HorizontalContact(floor, box);
    c.first = kFixed;
    c.second = index;
    out.push_back(c);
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

// Contacts between body `a` and body `b` (either order), appended to `out`.
void PairContacts(const Box& a, int ia, const Box& b, int ib, std::vector<Contact>& out) {
  auto add = [&](std::optional<Contact> c, int first, int second) {
    if (!c) return;
    c->first = first;
    c->second = second;
    out.push_back(*c);
  };
  add(HorizontalContact(a, b), ia, ib);
  add(HorizontalContact(b, a), ib, ia);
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

// The force values (kg weight) of one contact's columns.
using ContactForces = std::vector<double>;

// The corner-force generators of each contact kind, acting on the contact's `second`.
class ContactSet {
 public:
  explicit ContactSet(const EquilibriumSettings& settings)
      : horizontal_(FrictionGenerators(settings.friction)) {}

  int columns(const Contact& c) const { return 4 * static_cast<int>(generators(c.kind).size()); }
  const std::vector<Vec3>& generators(ContactKind kind) const {
    return kind == ContactKind::kHorizontal ? horizontal_
           : kind == ContactKind::kSideX    ? side_x_
                                            : side_y_;
  }

 private:
  std::vector<Vec3> horizontal_;
  std::vector<Vec3> side_x_{{1, 0, 0}}, side_y_{{0, 1, 0}};
};

// One LP over `active` bodies for one load case. Contacts whose ends are both active (or fixed)
// are variables; a contact with one end outside `active` is held at `held(contact)` (null: 0).
// Returns the variable contacts' forces, or nullopt when infeasible.
//
// Scaling (docs/stability.md): every body's force rows are divided by its weight and its
// torque rows by weight x its half largest extent (torques about its own centre), so each row
// is O(1) whatever the ticks and kg; columns are in units of the LP's mean body mass (g = 1).
// CLP's primal tolerance (1e-7 on these rows) is thus the feasibility tolerance: residual force
// <= ~1e-7 of each body's weight, residual torque <= ~1e-7 of weight x size.
template <typename Held>
std::optional<std::vector<std::pair<int, ContactForces>>> SolveCase(
    const std::vector<StackBody>& bodies, const std::vector<Contact>& contacts,
    const std::vector<int>& active, const std::vector<int>& contact_ids, const ContactSet& set,
    const LoadCase& load, const Held& held, StabilityStats* stats) {
  // Row block of each active body.
  std::vector<int> row_of(bodies.size(), -1);
  for (size_t k = 0; k < active.size(); ++k) row_of[active[k]] = static_cast<int>(6 * k);

  LinearProgram lp;
  std::vector<double> rhs(6 * active.size(), 0.0);
  std::vector<double> row_scale_force(active.size()), row_scale_torque(active.size());
  std::vector<Vec3> centre(active.size());
  for (size_t k = 0; k < active.size(); ++k) {
    const StackBody& b = bodies[active[k]];
    const double m = b.mass;
    const Box& box = b.box;
    double half = 0;
    for (int a = 0; a < 3; ++a) {
      centre[k][a] = 0.5 * (static_cast<double>(box.lo[a]) + static_cast<double>(box.hi[a]));
      half = std::max(half, 0.5 * static_cast<double>(box.hi[a] - box.lo[a]));
    }
    row_scale_force[k] = 1.0 / m;
    row_scale_torque[k] = 1.0 / (m * std::max(half, 0.5));
    // Contact forces balance the weight (-z) and the inertial load: sum F = m (-lx, -ly, 1).
    rhs[6 * k + 0] = -load.lateral_x;
    rhs[6 * k + 1] = -load.lateral_y;
    rhs[6 * k + 2] = 1;
  }

  // Adds one corner force (value per unit column, or a held value) to body `body`'s rows.
  auto body_k = [&](int body) { return body == kFixed ? -1 : row_of[body] / 6; };
  struct Pending {
    int contact;
    int first_col;
    double unit;
  };
  std::vector<Pending> variables;
  for (int id : contact_ids) {
    const Contact& c = contacts[id];
    const bool first_in = c.first == kFixed || row_of[c.first] >= 0;
    const bool second_in = c.second == kFixed || row_of[c.second] >= 0;
    if (!first_in && !second_in) continue;
    const std::vector<Vec3>& gens = set.generators(c.kind);
    const bool variable = first_in && second_in;
    const ContactForces* held_values = variable ? nullptr : held(id);
    if (!variable && held_values == nullptr) continue;  // held at 0
    // Column unit: the weight of the body the contact holds (or of the body at a wall), so a light
    // box on a heavy one has O(1) entries in its own rows.
    const double unit = bodies[c.second != kFixed ? c.second : c.first].mass;
    int first_col = -1;
    if (variable) {
      first_col = static_cast<int>(lp.col_lo.size());
      for (int j = 0; j < 4 * static_cast<int>(gens.size()); ++j) lp.AddColumn(0, kLpInfinity, 1);
      variables.push_back({id, first_col, unit});
    }
    for (int end = 0; end < 2; ++end) {
      const int body = end == 0 ? c.first : c.second;
      if (body == kFixed || row_of[body] < 0) continue;
      const int k = body_k(body);
      const double sign = end == 0 ? -1 : 1;
      for (int corner = 0; corner < 4; ++corner) {
        Vec3 r;
        for (int a = 0; a < 3; ++a) r[a] = c.corners[corner][a] - centre[k][a];
        for (size_t j = 0; j < gens.size(); ++j) {
          const int local = corner * static_cast<int>(gens.size()) + static_cast<int>(j);
          Vec3 f;
          for (int a = 0; a < 3; ++a) f[a] = sign * gens[j][a];
          const Vec3 t = Cross(r, f);
          if (variable) {
            for (int a = 0; a < 3; ++a) {
              if (f[a] != 0) lp.Set(6 * k + a, first_col + local, unit * f[a] * row_scale_force[k]);
              if (t[a] != 0)
                lp.Set(6 * k + 3 + a, first_col + local, unit * t[a] * row_scale_torque[k]);
            }
          } else {
            const double v = (*held_values)[local];
            if (v == 0) continue;
            for (int a = 0; a < 3; ++a) {
              rhs[6 * k + a] -= v * f[a] * row_scale_force[k];
              rhs[6 * k + 3 + a] -= v * t[a] * row_scale_torque[k];
            }
          }
        }
      }
    }
  }
  for (double v : rhs) lp.AddRow(v, v);

  const LpResult result = SolveLp(lp);
  if (stats != nullptr) {
    stats->lp_solves += 1;
    stats->lp_seconds += result.seconds;
  }
  if (!result.feasible) return std::nullopt;
  std::vector<std::pair<int, ContactForces>> out;
  out.reserve(variables.size());
  for (const Pending& p : variables) {
    const int n = set.columns(contacts[p.contact]);
    ContactForces f(n);
    for (int j = 0; j < n; ++j) f[j] = p.unit * result.x[p.first_col + j];
    out.emplace_back(p.contact, std::move(f));
  }
  return out;
}

// Every contact among `bodies`, the floor and the walls.
std::vector<Contact> AllContacts(const std::vector<StackBody>& bodies,
                                 const EquilibriumSettings& settings) {
  std::vector<Contact> out;
  for (size_t i = 0; i < bodies.size(); ++i) {
    FixedContacts(bodies[i].box, static_cast<int>(i), settings, out);
    for (size_t j = i + 1; j < bodies.size(); ++j) {
      PairContacts(bodies[i].box, static_cast<int>(i), bodies[j].box, static_cast<int>(j), out);
    }
  }
  return out;
}

std::vector<int> Iota(size_t n) {
  std::vector<int> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<int>(i);
  return v;
}

}  // namespace

bool StackInEquilibrium(const std::vector<StackBody>& bodies, const EquilibriumSettings& settings,
                        StabilityStats* stats) {
  if (bodies.empty()) return true;
  const ContactSet set(settings);
  const std::vector<Contact> contacts = AllContacts(bodies, settings);
  const std::vector<int> active = Iota(bodies.size());
  const std::vector<int> ids = Iota(contacts.size());
  auto none = [](int) -> const ContactForces* { return nullptr; };
  for (const LoadCase& load : LoadCases(settings)) {
    if (!SolveCase(bodies, contacts, active, ids, set, load, none, stats)) return false;
  }
  return true;
}

struct StackEquilibrium::State {
  EquilibriumSettings settings;
  std::vector<StackBody> bodies;
};

StackEquilibrium::StackEquilibrium(EquilibriumSettings settings)
    : state_(std::make_unique<State>()) {
  state_->settings = settings;
}
StackEquilibrium::~StackEquilibrium() = default;
StackEquilibrium::StackEquilibrium(StackEquilibrium&&) noexcept = default;
StackEquilibrium& StackEquilibrium::operator=(StackEquilibrium&&) noexcept = default;
StackEquilibrium::StackEquilibrium(const StackEquilibrium& other)
    : state_(std::make_unique<State>(*other.state_)) {}
StackEquilibrium& StackEquilibrium::operator=(const StackEquilibrium& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}

bool StackEquilibrium::Admits(const StackBody& candidate, StabilityStats* stats) const {
  std::vector<StackBody> bodies = state_->bodies;
  bodies.push_back(candidate);
  return StackInEquilibrium(bodies, state_->settings, stats);
}

void StackEquilibrium::Add(const StackBody& body) { state_->bodies.push_back(body); }

}  // namespace jp
