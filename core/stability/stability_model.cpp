#include "core/stability/stability_model.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <unordered_map>

#include "core/stability/contact_hull.h"
#include "core/stability/equilibrium.h"
#include "core/stability/load_path.h"
#include "core/stability/mass.h"

namespace jp {

using load_path::Contact;
using load_path::ContactHull;
using load_path::Share;

StabilityContext::StabilityContext(const Instance& instance)
    : instance_(&instance),
      masses_(StabilityMasses(instance)),
      level_(instance.options().stability.level),
      counters_(std::make_shared<Counters>()) {
  for (const ItemType& it : instance.items())
    load_limits_ = load_limits_ || std::isfinite(it.max_load);
}

StabilityContext StabilityContext::WithLevel(StabilityLevel level) const {
  StabilityContext out = *this;  // shares the counters
  out.level_ = level;
  out.bound_only_ = false;
  return out;
}

StabilityContext StabilityContext::Screening() const {
  if (instance_->options().stability.lateral_g <= 0) return WithLevel(StabilityLevel::kCom);
  StabilityContext out = WithLevel(StabilityLevel::kEquilibrium);
  out.bound_only_ = true;
  return out;
}

void StabilityContext::Count(const StabilityStats& delta) const {
  counters_->lp_solves += delta.lp_solves;
  counters_->lp_nanoseconds += static_cast<std::int64_t>(std::llround(delta.lp_seconds * 1e9));
}

StabilityStats StabilityContext::stats() const {
  return {counters_->lp_solves.load(),
          static_cast<double>(counters_->lp_nanoseconds.load()) * 1e-9};
}

namespace {

// Whether the margin to the contacts' hull is at least `m`. The hull contains every contact
// rectangle, so a point that far inside one of them passes without building or measuring the
// hull (`hull` null: a temporary one; else built there on first use and kept).
bool MarginAtLeast(const std::vector<Contact>& contacts, std::optional<ContactHull>* hull, double x,
                   double y, double m) {
  for (const Contact& r : contacts) {
    if (std::min({x - r.x_lo, r.x_hi - x, y - r.y_lo, r.y_hi - y}) >= m) return true;
  }
  if (contacts.size() <= 1) return false;  // the one rectangle is the hull; none: NaN fails
  if (!hull) return ContactHull(contacts).Margin(x, y) >= m;
  if (!*hull) hull->emplace(contacts);
  return (*hull)->Margin(x, y) >= m;
}

// A load a little over max_load from rounding in the split is not a violation.
bool WithinMaxLoad(double load, double max_load) {
  return load <= max_load + 1e-9 * std::max(1.0, max_load);
}

}  // namespace

struct BinStability::State {
  struct Unit {
    Box box;
    int item = 0;
    double mass = 0;
    std::vector<Contact> contacts;
    mutable std::optional<ContactHull> hull;         // built when first needed (one thread per bin)
    double carried = 0, moment_x = 0, moment_y = 0;  // loads resting on it and their moments
    std::vector<Share> shares;                       // its total on its supports
  };
  // What adding a candidate changes in the units below it.
  struct Update {
    int unit;
    double carried, moment_x, moment_y;
    std::vector<Share> shares;
  };
  struct Delta {
    double force = 0, moment_x = 0, moment_y = 0;
  };

  std::vector<Unit> units;
  std::unordered_map<Length, std::vector<int>> by_top;  // top z -> units ending there
  Length highest_base = -1;                             // max lo.z, for the prism test
  int max_class = 0;
  std::optional<StackEquilibrium> equilibrium;
  std::optional<Box> deck;  // DeckOf the bin: a pallet's floor carries only its deck

  // Scratch space for Admits (a bin is used by one thread at a time), to spare allocations.
  mutable std::vector<Contact> scratch_contacts;
  mutable std::vector<Share> scratch_shares, scratch_next;
  struct Pending {
    Length base;
    int unit;
    Delta delta;
  };
  mutable std::vector<Pending> scratch_pending;

  void ContactsOf(const Box& c, std::vector<Contact>& out) const {
    out.clear();
    if (c.lo.z == 0) {
      if (auto floor = load_path::FloorContact(c, deck)) out.push_back(*floor);
    } else if (auto it = by_top.find(c.lo.z); it != by_top.end()) {
      for (int j : it->second) {
        if (FootprintOverlap(c, units[j].box) > 0)
          out.push_back(load_path::ContactOf(c, units[j].box, j));
      }
    }
  }

  // The rules except equilibrium for `c` on the stack; on success, `updates` (if given) gets the
  // new loads of the units below, top-down.
  bool Check(const StabilityContext& context, const Box& c, int item,
             const std::vector<Contact>& contacts, std::vector<Share>& shares,
             std::vector<Update>* updates) const {
    const Instance& instance = context.instance();
    const ItemType& type = instance.items()[item];
    const int cls = type.pick_class;
    if (cls > 0 && max_class >= cls + 2) return false;
    if (highest_base >= c.hi.z) {  // something may lie in the prism above the candidate
      for (const Unit& u : units) {
        if (u.box.lo.z >= c.hi.z && FootprintOverlap(u.box, c) > 0) return false;
      }
    }
    for (const Contact& k : contacts) {
      if (k.support >= 0 && !instance.items()[units[k.support].item].stackable) return false;
    }
    const bool com = context.level() >= StabilityLevel::kCom;
    const double com_margin = static_cast<double>(instance.options().stability.com_margin);
    const double mass = context.mass(item);
    const double cx = load_path::CentreX(c), cy = load_path::CentreY(c);
    if (com && !MarginAtLeast(contacts, nullptr, cx, cy, com_margin)) return false;
    load_path::SplitByArea(mass, cx, cy, contacts, shares);
    if (!com && !context.load_limits()) return true;

    // Down the load path, top-down: a unit's loaders all have higher bases than it. The
    // down-closure is small, so a flat list scanned for its highest base will do.
    std::vector<Pending>& pending = scratch_pending;
    pending.clear();
    auto push = [&](const Share& now, const Share* before) {
      auto at = std::find_if(pending.begin(), pending.end(),
                             [&](const Pending& p) { return p.unit == now.support; });
      if (at == pending.end()) {
        pending.push_back({units[now.support].box.lo.z, now.support, {}});
        at = pending.end() - 1;
      }
      Delta& d = at->delta;
      d.force += now.force;
      d.moment_x += now.force * now.x;
      d.moment_y += now.force * now.y;
      if (before) {
        d.force -= before->force;
        d.moment_x -= before->force * before->x;
        d.moment_y -= before->force * before->y;
      }
    };
    for (const Share& s : shares) push(s, nullptr);
    std::vector<Share>& next = scratch_next;
    while (!pending.empty()) {
      auto first =
          std::max_element(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
            return a.base < b.base || (a.base == b.base && a.unit < b.unit);
          });
      const int i = first->unit;
      const Delta d = first->delta;
      *first = pending.back();
      pending.pop_back();
      const Unit& u = units[i];
      const double carried = u.carried + d.force;
      if (!WithinMaxLoad(carried, instance.items()[u.item].max_load)) return false;
      const double moment_x = u.moment_x + d.moment_x, moment_y = u.moment_y + d.moment_y;
      const double total = u.mass + carried;
      const double rx = (u.mass * load_path::CentreX(u.box) + moment_x) / total;
      const double ry = (u.mass * load_path::CentreY(u.box) + moment_y) / total;
      if (com && !MarginAtLeast(u.contacts, &u.hull, rx, ry, com_margin)) return false;
      load_path::SplitByArea(total, rx, ry, u.contacts, next);
      for (std::size_t k = 0; k < next.size(); ++k) push(next[k], &u.shares[k]);
      if (updates) updates->push_back({i, carried, moment_x, moment_y, next});
    }
    return true;
  }
};

BinStability::BinStability(const StabilityContext* context) : context_(context) {
  if (!context_ || !context_->strict()) return;
  state_ = std::make_unique<State>();
  state_->deck = DeckOf(context_->instance().bin());
  if (context_->level() == StabilityLevel::kEquilibrium) {
    const Instance& instance = context_->instance();
    const StabilityOptions& o = instance.options().stability;
    EquilibriumSettings settings{o.friction,
                                 o.lateral_g,
                                 instance.bin().walls,
                                 instance.bin().size,
                                 context_->bound_only(),
                                 DeckOf(instance.bin())};
    // The reserve for a dynamic shake: only where a lateral load is asked (lateral_g 0 plans
    // stay as they were).
    if (o.lateral_g > 0) settings.support_inset_per_height = 0.5 * o.lateral_margin;
    state_->equilibrium.emplace(settings);
  }
}
BinStability::~BinStability() = default;
BinStability::BinStability(BinStability&&) noexcept = default;
BinStability& BinStability::operator=(BinStability&&) noexcept = default;
BinStability::BinStability(const BinStability& o)
    : context_(o.context_), state_(o.state_ ? std::make_unique<State>(*o.state_) : nullptr) {}
BinStability& BinStability::operator=(const BinStability& o) {
  if (this != &o) {
    context_ = o.context_;
    state_ = o.state_ ? std::make_unique<State>(*o.state_) : nullptr;
  }
  return *this;
}

bool BinStability::Admits(const Box& box, int item) const {
  if (!state_) return true;
  std::vector<Contact>& contacts = state_->scratch_contacts;
  state_->ContactsOf(box, contacts);
  if (!state_->Check(*context_, box, item, contacts, state_->scratch_shares, nullptr)) {
    return false;
  }
  if (!state_->equilibrium) return true;
  StabilityStats stats;
  const bool ok = state_->equilibrium->Admits({box, context_->mass(item)}, &stats);
  context_->Count(stats);
  return ok;
}

void BinStability::Add(const Box& box, int item) {
  if (!state_) return;
  State& s = *state_;
  State::Unit unit{box, item, context_->mass(item), {}, {}, 0, 0, 0, {}};
  s.ContactsOf(box, unit.contacts);
  std::vector<State::Update> updates;
  s.Check(*context_, box, item, unit.contacts, unit.shares, &updates);
  for (State::Update& u : updates) {
    State::Unit& below = s.units[u.unit];
    below.carried = u.carried;
    below.moment_x = u.moment_x;
    below.moment_y = u.moment_y;
    below.shares = std::move(u.shares);
  }
  const int index = static_cast<int>(s.units.size());
  s.units.push_back(std::move(unit));
  s.by_top[box.hi.z].push_back(index);
  s.highest_base = std::max(s.highest_base, box.lo.z);
  s.max_class = std::max(s.max_class, context_->instance().items()[item].pick_class);
  if (s.equilibrium) s.equilibrium->Add({box, context_->mass(item)});
}

void SetLoadPathFigures(const Instance& instance, const std::vector<double>& masses,
                        PackedBin& bin) {
  std::vector<Box> boxes;
  std::vector<double> box_masses;
  boxes.reserve(bin.placements.size());
  box_masses.reserve(bin.placements.size());
  for (const Placement& p : bin.placements) {
    boxes.push_back(BoxAt(p.position, p.size));
    box_masses.push_back(masses[p.item]);
  }
  const std::vector<LoadPathUnit> path =
      EvaluateLoadPath(boxes, box_masses, DeckOf(instance.bin()));
  for (std::size_t k = 0; k < path.size(); ++k) {
    bin.placements[k].load = path[k].load;
    bin.placements[k].com_margin = path[k].margin;
  }
  bin.cog = CentreOfGravity(boxes, box_masses);
}

}  // namespace jp
