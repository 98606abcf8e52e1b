// Stability benchmark (issue 8): random pallet orders of two classes, mixed cartons and MPV-like
// (tests/core/random_orders.h, MakePalletOrder), on an unwrapped 1200 x 800 pallet (no walls),
// planned at each stability level; per level the bins and utilization, the planning time, the
// LP solves, whether every plan passes the checker, and the share of units that move in the
// Bullet simulation (sim/simulate.h) settle-only and under shakes of 0.1, 0.2 and 0.3 g. Then a
// cost table: a 1000-unit order at com against support, and 200-unit orders at equilibrium
// (of the levels in --levels; with a hash of their plans, to compare plans across changes).
//
//   build/bench/stability_bench [--orders N] [--seed S] [--threads T] [--quick]
//       [--mix cartons|mpv|both] [--levels support,com,eq0,eq0.2] [--units LO-HI]
//       [--height MM] [--planner jampack|ep-ffd|auto] [--search N] [--shakes 0.1,0.2,0.3]
//       [--no-sim] [--no-cost] [--cost-only] [--moves] [--walls] [--lateral-margin G]
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/planners/registry.h"
#include "service/common/allocator.h"
#include "sim/simulate.h"
#include "tests/core/random_orders.h"

using namespace jp;
using random_orders::MakePalletOrder;
using random_orders::PalletMix;
using random_orders::PalletOrderSpec;

namespace {

struct Level {
  std::string name;  // as in the tables and --levels
  StabilityLevel level;
  double lateral_g;
};

const Level kLevels[] = {
    {"support", StabilityLevel::kSupport, 0},
    {"com", StabilityLevel::kCom, 0},
    {"eq0", StabilityLevel::kEquilibrium, 0},
    {"eq0.2", StabilityLevel::kEquilibrium, 0.2},
};

std::string LevelTitle(const Level& l) {
  if (l.level == StabilityLevel::kSupport) return "support 0.75";
  if (l.level == StabilityLevel::kCom) return "com (margin 0)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "equilibrium, lateral_g %.1f", l.lateral_g);
  return buf;
}

struct Config {
  int orders = 100;
  std::uint64_t seed = 1;
  int threads = 2;
  bool quick = false;
  std::vector<PalletMix> mixes{PalletMix::kMixedCartons, PalletMix::kMpvLike};
  std::vector<Level> levels{std::begin(kLevels), std::end(kLevels)};
  std::int64_t units_lo = 20, units_hi = 150;
  Length height_mm = 1500;
  Planner planner = Planner::kJampack;
  int search_orders = -1;  // the default: automatic
  std::vector<double> shakes{0.1, 0.2, 0.3};
  bool sim = true, cost = true, main_table = true, moves = false;
  bool walls = false;  // --walls: a bin whose side walls carry lateral forces (a tote)
  double lateral_margin = StabilityOptions{}.lateral_margin;  // --lateral-margin (at lateral_g > 0)
};

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

PalletOrderSpec SpecFor(const Config& cfg, PalletMix mix, const Level& level, std::int64_t lo,
                        std::int64_t hi) {
  PalletOrderSpec spec;
  spec.mix = mix;
  spec.min_units = lo;
  spec.max_units = hi;
  spec.pallet_mm = {1200, 800, cfg.height_mm};
  spec.mpv_reference_mm = {600, 400, cfg.height_mm / 2};
  spec.walls = cfg.walls;  // unwrapped unless --walls
  spec.options.min_support = 0.75;
  spec.options.stability.level = level.level;
  spec.options.stability.lateral_g = level.lateral_g;
  spec.options.stability.lateral_margin = cfg.lateral_margin;
  return spec;
}

// What a moved unit looked like, to see which units move and why.
struct MovedKinds {
  long on_floor = 0, stacked = 0, slender = 0;  // slender: height > 1.5 x its narrower side
  long top = 0;                                 // nothing rests on it
};

struct OrderResult {
  bool planned = false, valid = false;
  long units = 0, placed = 0, bins = 0;
  double packed_m3 = 0, bin_m3 = 0;
  double packed_but_last_m3 = 0, bin_but_last_m3 = 0;  // every bin but the plan's last
  double wall_ms = 0, cpu_ms = 0;
  long lp_solves = 0;
  double lp_seconds = 0;
  std::uint64_t plan_hash = 0;  // PlanHash: the same plans before and after a change
  long settle_moved = 0;
  std::vector<long> shake_moved;  // per shake
  std::vector<MovedKinds> kinds;  // per shake
  MovedKinds settle_kinds;
  long all_slender = 0, all_stacked = 0;
  double sim_seconds = 0;
  bool sim_failed = false;
  std::string error;
};

void Classify(const std::vector<const Placement*>& by_body, const std::vector<int>& moved,
              const PackedBin& bin, MovedKinds* kinds) {
  for (int i : moved) {
    const Placement& p = *by_body[i];
    const Box b = BoxAt(p.position, p.size);
    (p.position.z == 0 ? kinds->on_floor : kinds->stacked) += 1;
    if (p.size[2] * 2 > 3 * std::min(p.size[0], p.size[1])) ++kinds->slender;
    bool carries = false;
    for (const Placement& q : bin.placements) {
      const Box c = BoxAt(q.position, q.size);
      if (c.lo.z == b.hi.z && FootprintOverlap(b, c) > 0) carries = true;
    }
    if (!carries) ++kinds->top;
  }
}

// FNV-1a over every placement's bin, item, unit, position, size and sequence.
std::uint64_t PlanHash(const Solution& plan) {
  std::uint64_t h = 14695981039346656037ull;
  auto mix = [&h](std::int64_t v) {
    for (int k = 0; k < 8; ++k) {
      h ^= static_cast<std::uint64_t>(v >> (8 * k)) & 0xff;
      h *= 1099511628211ull;
    }
  };
  for (std::size_t b = 0; b < plan.bins.size(); ++b) {
    for (const Placement& p : plan.bins[b].placements) {
      for (std::int64_t v : {static_cast<std::int64_t>(b), static_cast<std::int64_t>(p.item),
                             p.unit, p.position.x, p.position.y, p.position.z, p.size[0], p.size[1],
                             p.size[2], static_cast<std::int64_t>(p.sequence)}) {
        mix(v);
      }
    }
  }
  return h;
}

OrderResult RunOrder(const Config& cfg, const PalletOrderSpec& spec, std::uint64_t seed,
                     bool simulate) {
  OrderResult r;
  r.shake_moved.assign(cfg.shakes.size(), 0);
  r.kinds.assign(cfg.shakes.size(), {});
  random_orders::RandomOrder order = MakePalletOrder(seed, spec);
  if (!order.valid) {
    r.error = order.description;
    return r;
  }
  const Instance& in = order.instance;
  r.units = in.total_units();
  Params params;
  params.planner = cfg.planner;
  params.jampack.search_orders = cfg.search_orders;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = ThreadCpuMs();
  Result<Solution> plan = Optimize(in, params);
  r.cpu_ms = ThreadCpuMs() - c0;
  r.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!plan.ok()) {
    r.error = plan.status().ToString() + " on " + order.description;
    return r;
  }
  r.planned = true;
  const CheckReport report = CheckPlan(in, *plan);
  r.valid = report.ok();
  if (!r.valid) r.error = report.violations.at(0) + " on " + order.description;
  r.bins = static_cast<long>(plan->bins.size());
  r.lp_solves = plan->stability_stats.lp_solves;
  r.lp_seconds = plan->stability_stats.lp_seconds;
  r.plan_hash = PlanHash(*plan);
  const double m3_per_tick3 = 1e-9 / std::pow(static_cast<double>(spec.ticks_per_mm), 3);
  r.bin_m3 = static_cast<double>(VolumeOf(in.bin().size)) * m3_per_tick3 * r.bins;
  for (std::size_t b = 0; b < plan->bins.size(); ++b) {
    const PackedBin& bin = plan->bins[b];
    r.placed += static_cast<long>(bin.placements.size());
    const double m3 = static_cast<double>(PackedVolume(bin)) * m3_per_tick3;
    r.packed_m3 += m3;
    if (b + 1 < plan->bins.size()) {
      r.packed_but_last_m3 += m3;
      r.bin_but_last_m3 += static_cast<double>(VolumeOf(in.bin().size)) * m3_per_tick3;
    }
  }
  if (!simulate) return r;
  const double metres_per_tick = 0.001 / static_cast<double>(spec.ticks_per_mm);
  for (const PackedBin& bin : plan->bins) {
    // SceneOf's body order: by sequence.
    std::vector<const Placement*> by_body;
    for (const Placement& p : bin.placements) by_body.push_back(&p);
    std::stable_sort(by_body.begin(), by_body.end(), [](const Placement* a, const Placement* b) {
      return a->sequence < b->sequence;
    });
    for (const Placement* p : by_body) {
      r.all_stacked += p->position.z > 0;
      r.all_slender += p->size[2] * 2 > 3 * std::min(p->size[0], p->size[1]);
    }
    const sim::Scene scene = sim::SceneOf(in, bin, metres_per_tick);
    const std::size_t runs = std::max<std::size_t>(1, cfg.shakes.size());
    for (std::size_t s = 0; s < runs; ++s) {
      sim::Settings settings;
      settings.shake_g = cfg.shakes.empty() ? 0 : cfg.shakes[s];
      Result<sim::Report> rep = sim::Simulate(scene, settings);
      if (!rep.ok()) {
        r.sim_failed = true;
        r.error = "Simulate: " + rep.status().ToString();
        return r;
      }
      r.sim_seconds += rep->wall_seconds;
      if (s == 0) {  // the settle phase is the same in every run
        r.settle_moved += static_cast<long>(rep->moved_settle.size());
        Classify(by_body, rep->moved_settle, bin, &r.settle_kinds);
      }
      if (!cfg.shakes.empty()) {
        r.shake_moved[s] += static_cast<long>(rep->moved_shake.size());
        Classify(by_body, rep->moved_shake, bin, &r.kinds[s]);
      }
    }
  }
  return r;
}

// Runs job(i) for i in [0, n) on `threads` threads; results land by index.
void ParallelFor(int n, int threads, const std::function<void(int)>& job) {
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) job(i);
    });
  }
  for (std::thread& th : pool) th.join();
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

struct LevelSummary {
  long orders = 0, planned = 0, invalid = 0, units = 0, placed = 0, bins = 0, sim_failed = 0;
  double packed_m3 = 0, bin_m3 = 0, lp_seconds = 0, sim_seconds = 0;
  double packed_but_last_m3 = 0, bin_but_last_m3 = 0;
  long lp_solves = 0, settle_moved = 0, all_slender = 0, all_stacked = 0;
  std::vector<long> shake_moved;
  std::vector<MovedKinds> kinds;
  MovedKinds settle_kinds;
  std::vector<double> wall_ms, cpu_ms;
  std::vector<std::string> errors;
  double Utilization() const { return bin_m3 > 0 ? packed_m3 / bin_m3 : 0; }
  double UtilizationButLast() const {
    return bin_but_last_m3 > 0 ? packed_but_last_m3 / bin_but_last_m3 : 0;
  }
};

LevelSummary Summarize(const std::vector<OrderResult>& results, std::size_t shakes) {
  LevelSummary s;
  s.shake_moved.assign(shakes, 0);
  s.kinds.assign(shakes, {});
  for (const OrderResult& r : results) {
    ++s.orders;
    s.units += r.units;
    if (!r.error.empty() && s.errors.size() < 3) s.errors.push_back(r.error);
    if (!r.planned) continue;
    ++s.planned;
    s.invalid += !r.valid;
    s.sim_failed += r.sim_failed;
    s.placed += r.placed;
    s.bins += r.bins;
    s.packed_m3 += r.packed_m3;
    s.bin_m3 += r.bin_m3;
    s.packed_but_last_m3 += r.packed_but_last_m3;
    s.bin_but_last_m3 += r.bin_but_last_m3;
    s.lp_solves += r.lp_solves;
    s.lp_seconds += r.lp_seconds;
    s.sim_seconds += r.sim_seconds;
    s.settle_moved += r.settle_moved;
    s.all_slender += r.all_slender;
    s.all_stacked += r.all_stacked;
    s.wall_ms.push_back(r.wall_ms);
    s.cpu_ms.push_back(r.cpu_ms);
    auto add = [](MovedKinds& a, const MovedKinds& b) {
      a.on_floor += b.on_floor;
      a.stacked += b.stacked;
      a.slender += b.slender;
      a.top += b.top;
    };
    add(s.settle_kinds, r.settle_kinds);
    for (std::size_t k = 0; k < shakes; ++k) {
      s.shake_moved[k] += r.shake_moved[k];
      add(s.kinds[k], r.kinds[k]);
    }
  }
  return s;
}

double Percent(long part, long whole) { return whole > 0 ? 100.0 * part / whole : 0; }

void MainTables(const Config& cfg) {
  const char* planner = EntryOf(cfg.planner).name.data();
  for (PalletMix mix : cfg.mixes) {
    std::printf(
        "\n### %s: %d orders of %lld-%lld units, pallet 1200x800x%lld mm %s, planner %s "
        "(search_orders %d), seed %llu, min_support 0.75, lateral_margin %g\n\n",
        random_orders::PalletMixName(mix), cfg.orders, static_cast<long long>(cfg.units_lo),
        static_cast<long long>(cfg.units_hi), static_cast<long long>(cfg.height_mm),
        cfg.walls ? "with walls" : "unwrapped", planner, cfg.search_orders,
        static_cast<unsigned long long>(cfg.seed), cfg.lateral_margin);
    std::printf(
        "| level | units | unpacked | bins | util %% | vs support | util but last %% | wall ms "
        "mean | p95 | cpu ms mean | p95 | LP solves/order | LP s/order | invalid | settle %%");
    for (double g : cfg.shakes) std::printf(" | %.1f g %%", g);
    std::printf(
        " | sim s |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:");
    for (std::size_t k = 0; k < cfg.shakes.size(); ++k) std::printf("|---:");
    std::printf("|---:|\n");
    std::fflush(stdout);
    double support_util = 0;
    std::vector<LevelSummary> summaries;
    for (const Level& level : cfg.levels) {
      const PalletOrderSpec spec = SpecFor(cfg, mix, level, cfg.units_lo, cfg.units_hi);
      std::vector<OrderResult> results(cfg.orders);
      // The same seeds at every level: the same orders, planned to each level.
      ParallelFor(cfg.orders, cfg.threads, [&](int i) {
        results[i] = RunOrder(cfg, spec, cfg.seed + static_cast<std::uint64_t>(i), cfg.sim);
      });
      const LevelSummary s = Summarize(results, cfg.shakes.size());
      if (level.level == StabilityLevel::kSupport) support_util = s.Utilization();
      char vs[32] = "";
      if (support_util > 0) {
        std::snprintf(vs, sizeof vs, "%+.1f %%", 100.0 * (s.Utilization() / support_util - 1));
      }
      std::printf(
          "| %s | %ld | %ld | %ld | %.1f | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f | %.3f | "
          "%ld",
          LevelTitle(level).c_str(), s.units, s.units - s.placed, s.bins, 100 * s.Utilization(), vs,
          100 * s.UtilizationButLast(), Mean(s.wall_ms), Percentile(s.wall_ms, 0.95),
          Mean(s.cpu_ms), Percentile(s.cpu_ms, 0.95),
          s.planned ? double(s.lp_solves) / s.planned : 0.0,
          s.planned ? s.lp_seconds / s.planned : 0.0, s.invalid + (s.orders - s.planned));
      if (cfg.sim) {
        std::printf(" | %.2f", Percent(s.settle_moved, s.placed));
        for (long m : s.shake_moved) std::printf(" | %.2f", Percent(m, s.placed));
        std::printf(" | %.0f |\n", s.sim_seconds);
      } else {
        std::printf(" | -");
        for (std::size_t k = 0; k < cfg.shakes.size(); ++k) std::printf(" | -");
        std::printf(" | - |\n");
      }
      std::fflush(stdout);
      summaries.push_back(s);
    }
    for (std::size_t l = 0; l < summaries.size(); ++l) {
      for (const std::string& e : summaries[l].errors) {
        std::printf("\n%s: %s", cfg.levels[l].name.c_str(), e.substr(0, 400).c_str());
      }
      if (summaries[l].sim_failed > 0) {
        std::printf("\n%s: %ld orders whose simulation failed", cfg.levels[l].name.c_str(),
                    summaries[l].sim_failed);
      }
    }
    if (cfg.sim && cfg.moves) {
      std::printf(
          "\n\nWhich units moved (%s): on the floor, stacked, slender (height > 1.5 x the "
          "narrower side), nothing on top; and the shares of all placed units\n\n",
          random_orders::PalletMixName(mix));
      std::printf(
          "| level | phase | moved | floor | stacked | slender | top | all stacked %% "
          "| all slender %% |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
      for (std::size_t l = 0; l < summaries.size(); ++l) {
        const LevelSummary& s = summaries[l];
        auto row = [&](const std::string& phase, long moved, const MovedKinds& k) {
          std::printf("| %s | %s | %ld | %ld | %ld | %ld | %ld | %.1f | %.1f |\n",
                      cfg.levels[l].name.c_str(), phase.c_str(), moved, k.on_floor, k.stacked,
                      k.slender, k.top, Percent(s.all_stacked, s.placed),
                      Percent(s.all_slender, s.placed));
        };
        row("settle", s.settle_moved, s.settle_kinds);
        for (std::size_t k = 0; k < cfg.shakes.size(); ++k) {
          char phase[32];
          std::snprintf(phase, sizeof phase, "%.1f g", cfg.shakes[k]);
          row(phase, s.shake_moved[k], s.kinds[k]);
        }
      }
    }
    std::printf("\n");
  }
}

// Planning time alone (no simulation), one thread, each order `reps` times (the median counts).
struct Timing {
  double cpu_ms = 0, wall_ms = 0;
  long bins = 0;
  bool valid = true;
};

Timing TimeOrder(const Config& cfg, const PalletOrderSpec& spec, std::uint64_t seed, int reps) {
  std::vector<double> cpu, wall;
  Timing t;
  for (int k = 0; k < reps; ++k) {
    OrderResult r = RunOrder(cfg, spec, seed, false);
    cpu.push_back(r.cpu_ms);
    wall.push_back(r.wall_ms);
    t.bins = r.bins;
    t.valid = t.valid && r.valid;
  }
  t.cpu_ms = Percentile(cpu, 0.5);
  t.wall_ms = Percentile(wall, 0.5);
  return t;
}

void ComCostTable(const Config& cfg) {
  const int reps = cfg.quick ? 3 : 11;  // a 1000-unit plan takes milliseconds
  const int big_orders = cfg.quick ? 1 : 5;
  std::printf(
      "\n### Cost: 1000-unit orders (cartons), com vs support, planner %s, one thread, median of "
      "%d runs\n\n| seed | support cpu ms | com cpu ms | com / support | support wall ms | com "
      "wall ms | bins support | bins com | valid "
      "|\n|---:|---:|---:|---:|---:|---:|---:|---:|---|\n",
      EntryOf(cfg.planner).name.data(), reps);
  double sum_support = 0, sum_com = 0;
  for (int k = 0; k < big_orders; ++k) {
    const std::uint64_t seed = cfg.seed + 1000 + static_cast<std::uint64_t>(k);
    const Timing s =
        TimeOrder(cfg, SpecFor(cfg, PalletMix::kMixedCartons, kLevels[0], 1000, 1000), seed, reps);
    const Timing c =
        TimeOrder(cfg, SpecFor(cfg, PalletMix::kMixedCartons, kLevels[1], 1000, 1000), seed, reps);
    sum_support += s.cpu_ms;
    sum_com += c.cpu_ms;
    std::printf("| %llu | %.1f | %.1f | %.2f | %.1f | %.1f | %ld | %ld | %s |\n",
                static_cast<unsigned long long>(seed), s.cpu_ms, c.cpu_ms,
                s.cpu_ms > 0 ? c.cpu_ms / s.cpu_ms : 0, s.wall_ms, c.wall_ms, s.bins, c.bins,
                s.valid && c.valid ? "yes" : "NO");
    std::fflush(stdout);
  }
  std::printf("\ncom adds %+.1f %% CPU time in all (goal <= +20 %%)\n",
              sum_support > 0 ? 100 * (sum_com / sum_support - 1) : 0);
}

bool HasLevel(const Config& cfg, const Level& level) {
  return std::any_of(cfg.levels.begin(), cfg.levels.end(),
                     [&](const Level& l) { return l.name == level.name; });
}

// The tables of the levels in cfg.levels (all by default): the 1000-unit one with support or
// com, the 200-unit one's rows of eq0 and eq0.2.
void CostTables(const Config& cfg) {
  if (HasLevel(cfg, kLevels[0]) || HasLevel(cfg, kLevels[1])) ComCostTable(cfg);
  const int eq_orders = cfg.quick ? 3 : 10;
  std::printf(
      "\n### Cost: 200-unit orders at equilibrium, planner %s, one thread, %d orders per mix\n\n"
      "| mix | lateral_g | cpu ms mean | cpu ms max | wall ms mean | wall ms max | LP solves "
      "mean | under 2 s CPU | valid | bins | plans hash |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---|\n",
      EntryOf(cfg.planner).name.data(), eq_orders);
  for (PalletMix mix : cfg.mixes) {
    for (const Level& level : {kLevels[2], kLevels[3]}) {
      if (!HasLevel(cfg, level)) continue;
      std::vector<double> cpu, wall;
      long solves = 0, under = 0, valid = 0, bins = 0;
      std::uint64_t plans_hash = 0;
      for (int k = 0; k < eq_orders; ++k) {
        const std::uint64_t seed = cfg.seed + 2000 + static_cast<std::uint64_t>(k);
        OrderResult r = RunOrder(cfg, SpecFor(cfg, mix, level, 200, 200), seed, false);
        cpu.push_back(r.cpu_ms);
        wall.push_back(r.wall_ms);
        solves += r.lp_solves;
        under += r.cpu_ms < 2000;  // CPU: the shared machine's wall clock is noise
        valid += r.valid;
        bins += r.bins;
        plans_hash = plans_hash * 31 + r.plan_hash;
      }
      std::printf(
          "| %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f | %ld/%d | %ld/%d | %ld | %016llx |\n",
          random_orders::PalletMixName(mix), level.lateral_g, Mean(cpu), Percentile(cpu, 1.0),
          Mean(wall), Percentile(wall, 1.0), static_cast<double>(solves) / eq_orders, under,
          eq_orders, valid, eq_orders, bins, static_cast<unsigned long long>(plans_hash));
      std::fflush(stdout);
    }
  }
}

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, ',');) out.push_back(part);
  return out;
}

int Usage() {
  std::fprintf(stderr,
               "usage: stability_bench [--orders N] [--seed S] [--threads T] [--quick]\n"
               "  [--mix cartons|mpv|both] [--levels support,com,eq0,eq0.2] [--units LO-HI]\n"
               "  [--height MM] [--planner jampack|ep-ffd|auto] [--search N]\n"
               "  [--shakes 0.1,0.2,0.3] [--no-sim] [--no-cost] [--cost-only] [--moves]\n"
               "  [--walls] [--lateral-margin G] [--default-malloc]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  // The service's allocator settings (service/common/allocator.h); --default-malloc leaves
  // glibc's defaults, to compare.
  bool default_malloc = false;
  for (int a = 1; a < argc; ++a) default_malloc |= std::string_view(argv[a]) == "--default-malloc";
  if (!default_malloc) jp::service::KeepFreedMemoryForPlanning();
  Config cfg;
  bool orders_given = false;
  for (int a = 1; a < argc; ++a) {
    const std::string flag = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", flag.c_str());
        std::exit(Usage());
      }
      return argv[++a];
    };
    if (flag == "--default-malloc") {
      continue;  // read above
    } else if (flag == "--orders") {
      cfg.orders = std::atoi(value().c_str());
      orders_given = true;
    } else if (flag == "--seed") {
      cfg.seed = std::strtoull(value().c_str(), nullptr, 10);
    } else if (flag == "--threads") {
      cfg.threads = std::atoi(value().c_str());
    } else if (flag == "--quick") {
      cfg.quick = true;
    } else if (flag == "--mix") {
      const std::string m = value();
      if (m == "cartons") cfg.mixes = {PalletMix::kMixedCartons};
      else if (m == "mpv") cfg.mixes = {PalletMix::kMpvLike};
      else if (m != "both") return Usage();
    } else if (flag == "--levels") {
      cfg.levels.clear();
      for (const std::string& name : SplitCommas(value())) {
        const Level* found = nullptr;
        for (const Level& l : kLevels) found = l.name == name ? &l : found;
        if (found == nullptr) return Usage();
        cfg.levels.push_back(*found);
      }
    } else if (flag == "--units") {
      const std::string v = value();
      const std::size_t dash = v.find('-');
      if (dash == std::string::npos) return Usage();
      cfg.units_lo = std::atoll(v.substr(0, dash).c_str());
      cfg.units_hi = std::atoll(v.substr(dash + 1).c_str());
      if (cfg.units_lo < 1 || cfg.units_hi < cfg.units_lo) return Usage();
    } else if (flag == "--height") {
      cfg.height_mm = std::atoll(value().c_str());
    } else if (flag == "--planner") {
      const PlannerEntry* e = FindPlanner(value());
      if (e == nullptr) return Usage();
      cfg.planner = e->planner;
    } else if (flag == "--search") {
      cfg.search_orders = std::atoi(value().c_str());
    } else if (flag == "--shakes") {
      cfg.shakes.clear();
      for (const std::string& g : SplitCommas(value())) cfg.shakes.push_back(std::atof(g.c_str()));
    } else if (flag == "--no-sim") {
      cfg.sim = false;
    } else if (flag == "--no-cost") {
      cfg.cost = false;
    } else if (flag == "--cost-only") {
      cfg.main_table = false;
    } else if (flag == "--moves") {
      cfg.moves = true;
    } else if (flag == "--walls") {
      cfg.walls = true;
    } else if (flag == "--lateral-margin") {
      cfg.lateral_margin = std::atof(value().c_str());
      if (!(cfg.lateral_margin >= 0 && cfg.lateral_margin <= kMaxLateralMargin)) return Usage();
    } else {
      return Usage();
    }
  }
  if (cfg.quick && !orders_given) cfg.orders = 10;
  if (cfg.orders < 1 || cfg.height_mm < 1) return Usage();
  if (cfg.main_table) MainTables(cfg);
  if (cfg.cost) CostTables(cfg);
  return 0;
}
