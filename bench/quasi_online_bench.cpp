// The quasi-online policy (issue 10, thesis 002 §3-3, §3-4, Tables 4-13 and 4-14):
// (1) the thesis's protocol: random sets of N = 2..10 items from picnic_items.csv (cuboids, all
//     six orientations), container 50 x 34 x 16 cm, min_support 0.75 with the heightmap's ratio
//     term (beta 10), one lookahead item; a set succeeds when every arrival order packs all of
//     it into one bin (all orders for N <= 5, else --orders sampled ones). Beside it: the
//     oracle's offline success on the same sets (can the set be packed at all: the heightmap
//     planner, its sort included) and the oracle alone online on the same orders.
// (2) with --mpv: the sliding window on MPV n = 50, classes 1, 4-8, yaw 0/90 degrees, random
//     arrival order, one lookahead item, n_bin units per bin (Table 4-14).
// Every completed plan goes through the checker.
//   build/bench/quasi_online_bench [--sets K] [--orders M] [--threads T] [--budget-ms B]
//       [--nmax N] [--pick-classes] [--mpv] [--mpv-only] [--window-scale F] [--seed S]
//       [--csv FILE]
//       [--mpv-dir DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/mpv_instances.h"
#include "bench/picnic_items.h"
#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/planners/quasi_online/arrival_orders.h"
#include "core/planners/quasi_online/quasi_online.h"
#include "core/space/support.h"

namespace jp {
namespace {

using bench::CsvItem;
using bench::ReadPicnic;

// One arrival order fed to an online planner: each unit with the next `lookahead` known and
// the rest as the catalogue still to come. `open_bins`: a unit that fits nowhere opens the next
// bin (else the order fails). The plan as a Solution, for the checker.
struct Fed {
  bool all_placed = true;
  Solution plan;
};

void Finish(const Instance& in, const std::vector<int>& order, Solution& plan);

Fed Feed(OnlinePlanner& planner, const Instance& in, const std::vector<int>& order, int lookahead,
         bool open_bins) {
  Fed out;
  planner.OpenBin();
  out.plan.bins.emplace_back();
  std::vector<std::int64_t> remaining(in.items().size(), 0);
  for (int t : order) ++remaining[t];
  std::vector<std::int64_t> unit(in.items().size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int t = order[k];
    --remaining[t];
    std::vector<ItemType> known, to_come;
    for (std::size_t n = k + 1; n < order.size() && n <= k + lookahead; ++n) {
      known.push_back(in.items()[order[n]]);
    }
    for (std::size_t i = 0; i < remaining.size(); ++i) {
      if (remaining[i] == 0) continue;
      to_come.push_back(in.items()[i]);
      to_come.back().quantity = remaining[i];
    }
    const ItemType& item = in.items()[t];
    std::optional<OnlinePlacement> p = planner.Propose(item, known, to_come);
    if (!p && open_bins) {
      planner.OpenBin();
      out.plan.bins.emplace_back();
      p = planner.Propose(item, known, to_come);
    }
    if (!p) {
      out.all_placed = false;
      return out;
    }
    planner.Commit(item, *p);
    PackedBin& bin = out.plan.bins.back();
    bin.placements.push_back(
        {t, unit[t]++, p->at, p->size, static_cast<int>(bin.placements.size()), p->support});
  }
  std::erase_if(out.plan.bins, [](const PackedBin& b) { return b.placements.empty(); });
  Finish(in, order, out.plan);
  return out;
}

// The thesis's sliding window (§3-4): each bin is offered a set of n_bin units (those carried
// over first, then the next arrivals); the units of a set that do not fit are carried to the
// next set; the bin closes after its set.
Fed FeedWindow(OnlinePlanner& planner, const Instance& in, const std::vector<int>& order,
               int lookahead, int n_bin) {
  Fed out;
  std::vector<int> carried;
  std::size_t next = 0;
  std::vector<std::int64_t> unit(in.items().size(), 0);
  while (next < order.size() || !carried.empty()) {
    std::vector<int> set = std::move(carried);
    carried.clear();
    while (static_cast<int>(set.size()) < n_bin && next < order.size())
      set.push_back(order[next++]);
    planner.OpenBin();
    PackedBin bin;
    for (std::size_t k = 0; k < set.size(); ++k) {
      std::vector<int> after(set.begin() + k + 1, set.end());
      after.insert(after.end(), order.begin() + next, order.end());
      std::vector<ItemType> known, to_come;
      for (std::size_t n = 0; n < after.size() && n < static_cast<std::size_t>(lookahead); ++n) {
        known.push_back(in.items()[after[n]]);
      }
      std::vector<std::int64_t> remaining(in.items().size(), 0);
      for (int t : after) ++remaining[t];
      for (std::size_t i = 0; i < remaining.size(); ++i) {
        if (remaining[i] == 0) continue;
        to_come.push_back(in.items()[i]);
        to_come.back().quantity = remaining[i];
      }
      const ItemType& item = in.items()[set[k]];
      std::optional<OnlinePlacement> p = planner.Propose(item, known, to_come);
      if (!p) {
        carried.push_back(set[k]);
        continue;
      }
      planner.Commit(item, *p);
      bin.placements.push_back({set[k], unit[set[k]]++, p->at, p->size,
                                static_cast<int>(bin.placements.size()), p->support});
    }
    if (bin.placements.empty()) {  // a unit fits no empty bin
      out.all_placed = false;
      break;
    }
    out.plan.bins.push_back(std::move(bin));
  }
  Finish(in, order, out.plan);
  return out;
}

// The figures Optimize's finishing step fills in from final geometry, which the checker reads.
void Finish(const Instance& in, const std::vector<int>& order, Solution& plan) {
  const StabilityContext stability(in);
  for (PackedBin& bin : plan.bins) {
    SetFinalSupport(bin.placements, DeckOf(in.bin()));
    SetLoadPathFigures(in, stability.masses(), bin);
  }
  Volume volume = 0;
  for (int t : order) volume += VolumeOf(in.items()[t].size);
  plan.volume_lower_bound = VolumeLowerBound(volume, in.bin().size);
}

std::vector<std::vector<int>> OrdersOf(int n, int sampled, std::mt19937_64& rng) {
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::vector<std::vector<int>> out;
  if (n <= 5) {
    do out.push_back(order);
    while (std::next_permutation(order.begin(), order.end()));
    return out;
  }
  for (int s = 0; s < sampled; ++s) {
    std::shuffle(order.begin(), order.end(), rng);
    out.push_back(order);
  }
  return out;
}

struct Options {
  int sets = 100;
  int orders = 20;
  int threads = 2;
  int budget_ms = 100;
  int nmax = 10;
  bool pick_classes = false;  // --pick-classes: the semi-deterministic tree (§3-3-2)
  int window_scale = 1;       // --window-scale: n_bin times this (MPV)
  bool picnic = true;
  bool mpv = false;
  std::uint64_t seed = 1;
  std::string csv = JP_SHARED_DIR "/data/picnic_items.csv";
  std::string mpv_dir = JP_SHARED_DIR "/bench/mpv";
};

Params PolicyParams(const Options& o, int window) {
  Params params{.planner = Planner::kQuasiOnline};
  params.threads = o.threads;
  params.quasi_online.lookahead = 1;
  params.quasi_online.decision_budget = std::chrono::milliseconds(o.budget_ms);
  params.quasi_online.window_units = window;
  return params;
}

int Picnic(const Options& o, long& invalid) {
  const std::vector<CsvItem> catalogue = ReadPicnic(o.csv);
  if (catalogue.empty()) {
    std::fprintf(stderr, "error: cannot read %s\n", o.csv.c_str());
    return 2;
  }
  std::printf(
      "picnic: %zu items, container 500 x 340 x 160 mm, %d sets per N, six orientations, "
      "min_support 0.75, beta 10, lookahead 1, %d threads, budget %d ms; all orders for N <= 5, "
      "else %d sampled%s\n",
      catalogue.size(), o.sets, o.threads, o.budget_ms, o.orders,
      o.pick_classes ? "; pick classes (pick_sequence)" : "");
  std::printf("%3s | %8s %8s %8s | %9s %8s %8s %9s | %8s\n", "N", "oracle", "HM onl.", "policy",
              "fallback", "mean ms", "max ms", "calls/set", "wall s");
  std::mt19937_64 rng(o.seed);  // the sets are heightmap_bench's for the same seed
  std::mt19937_64 order_rng(o.seed + 1);
  for (int n = 2; n <= o.nmax; ++n) {
    const auto t0 = std::chrono::steady_clock::now();
    int oracle_ok = 0, alone_ok = 0, policy_ok = 0;
    std::int64_t decisions = 0, fallbacks = 0, calls = 0;
    double total_ms = 0, max_ms = 0;
    for (int s = 0; s < o.sets; ++s) {
      const std::vector<int> pick = bench::ShuffledPicnic(catalogue.size(), rng);
      InstanceBuilder b;
      b.SetBin({{500, 340, 160}});
      for (int k = 0; k < n; ++k) {
        const CsvItem& c = catalogue[pick[k]];
        ItemType item{c.name + "#" + std::to_string(k), c.size, 1, 0, Rotation::kAny};
        if (o.pick_classes) item.pick_class = c.pick_class;
        b.AddItem(item);
      }
      Result<Instance> in = std::move(b).Build();
      if (!in.ok()) {
        std::fprintf(stderr, "error: %s\n", in.status().ToString().c_str());
        return 1;
      }
      Result<Solution> offline = Optimize(*in, {.planner = Planner::kHeightmap});
      if (!offline.ok() || !CheckPlan(*in, *offline).ok()) ++invalid;
      oracle_ok += offline.ok() && offline->bins.size() == 1 && offline->unpacked.empty();

      const StabilityContext stability(*in);
      const Params params = PolicyParams(o, 0);
      bool alone_all = true, policy_all = true;
      std::vector<std::vector<int>> orders;
      if (o.pick_classes) {  // only the orders the classes allow arrive
        std::vector<int> classes, units;
        for (const ItemType& item : in->items()) {
          classes.push_back(item.pick_class);
          units.push_back(static_cast<int>(units.size()));
        }
        orders =
            ArrivalOrders(classes, {}, units, n <= 5 ? 120 : o.orders, units.size(), order_rng());
      } else {
        orders = OrdersOf(n, o.orders, order_rng);
      }
      for (const std::vector<int>& order : orders) {
        if (alone_all) {
          std::unique_ptr<OnlinePlanner> alone = MakeHeightmapOnline(stability, params.heightmap);
          alone_all = Feed(*alone, *in, order, 1, false).all_placed;
        }
        if (policy_all) {
          std::unique_ptr<QuasiOnlinePlanner> policy = MakeQuasiOnline(stability, params);
          const Fed fed = Feed(*policy, *in, order, 1, false);
          const QuasiOnlineStats st = policy->Stats();
          decisions += st.decisions;
          fallbacks += st.fallbacks;
          calls += st.oracle_calls;
          total_ms += st.total_decision_ms;
          max_ms = std::max(max_ms, st.max_decision_ms);
          policy_all = fed.all_placed;
          if (fed.all_placed) {
            const CheckReport report = CheckPlan(*in, fed.plan);
            if (!report.ok()) {
              if (invalid++ < 3)
                std::fprintf(stderr, "invalid: %s\n", report.violations[0].c_str());
            }
          }
        }
        if (!alone_all && !policy_all) break;  // the set has failed for both
      }
      alone_ok += alone_all;
      policy_ok += policy_all;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%3d | %7.0f%% %7.0f%% %7.0f%% | %8.1f%% %8.2f %8.1f %9.1f | %8.1f\n", n,
                100.0 * oracle_ok / o.sets, 100.0 * alone_ok / o.sets, 100.0 * policy_ok / o.sets,
                decisions ? 100.0 * fallbacks / decisions : 0.0,
                decisions ? total_ms / decisions : 0.0, max_ms, static_cast<double>(calls) / o.sets,
                wall);
    std::fflush(stdout);
  }
  return 0;
}

int Mpv(const Options& o, long& invalid) {
  struct ClassRow {
    int cls, n_bin;
    double thesis;
  };
  const ClassRow rows[] = {{1, 9, 17.5}, {4, 4, 32.9}, {5, 6, 14.5},
                           {6, 8, 15.8}, {7, 7, 11.6}, {8, 6, 14.9}};
  auto l2 = bench::ReadMpvL2(o.mpv_dir + "/bounds.txt");
  std::printf(
      "\nMPV n = 50, yaw 0/90, min_support 0, random arrival order, lookahead 1, at most n_bin "
      "units a bin, %d threads, budget %d ms: mean bins per instance over 10.\n"
      "window: the thesis's sliding window (a set of n_bin units per bin, the unfitted ones "
      "carried to the next set); 1-bound: a unit that fits no more closes the bin\n",
      o.threads, o.budget_ms);
  std::printf("%5s %5s | %6s %8s %8s %8s | %9s %8s %8s\n", "class", "n_bin", "L2", "window",
              "1-bound", "thesis", "fallback", "mean ms", "max ms");
  double sums[3] = {};
  std::mt19937_64 rng(o.seed);
  for (ClassRow row : rows) {
    row.n_bin *= o.window_scale;
    long bins = 0, bins_bounded = 0, sum_l2 = 0;
    std::int64_t decisions = 0, fallbacks = 0;
    double total_ms = 0, max_ms = 0;
    for (int i = 1; i <= 10; ++i) {
      sum_l2 += l2[{row.cls, 50, i}];
      const std::string path =
          o.mpv_dir + "/class" + std::to_string(row.cls) + "/n50_" + std::to_string(i) + ".txt";
      std::optional<Instance> in = bench::ReadMpvInstance(path, Rotation::kUpright, 0);
      if (!in) {
        std::fprintf(stderr, "error: cannot read %s\n", path.c_str());
        return 2;
      }
      std::vector<int> order;
      for (int t = 0; t < static_cast<int>(in->items().size()); ++t) {
        order.insert(order.end(), static_cast<std::size_t>(in->items()[t].quantity), t);
      }
      std::shuffle(order.begin(), order.end(), rng);
      const StabilityContext stability(*in);
      std::unique_ptr<QuasiOnlinePlanner> bounded =
          MakeQuasiOnline(stability, PolicyParams(o, row.n_bin));
      std::unique_ptr<QuasiOnlinePlanner> policy =
          MakeQuasiOnline(stability, PolicyParams(o, row.n_bin));
      const Fed fed_bounded = Feed(*bounded, *in, order, 1, true);
      const Fed fed = FeedWindow(*policy, *in, order, 1, row.n_bin);
      for (const Fed* f : {&fed_bounded, &fed}) {
        const CheckReport report = CheckPlan(*in, f->plan);
        if (!f->all_placed || !report.ok()) {
          if (invalid++ < 3) {
            std::fprintf(stderr, "invalid: %s\n",
                         report.ok() ? "not all placed" : report.violations[0].c_str());
          }
        }
      }
      bins_bounded += static_cast<long>(fed_bounded.plan.bins.size());
      bins += static_cast<long>(fed.plan.bins.size());
      const QuasiOnlineStats st = policy->Stats();
      decisions += st.decisions;
      fallbacks += st.fallbacks;
      total_ms += st.total_decision_ms;
      max_ms = std::max(max_ms, st.max_decision_ms);
    }
    std::printf("%5d %5d | %6.1f %8.1f %8.1f %8.1f | %8.1f%% %8.2f %8.1f\n", row.cls, row.n_bin,
                sum_l2 / 10.0, bins / 10.0, bins_bounded / 10.0, row.thesis,
                decisions ? 100.0 * fallbacks / decisions : 0.0,
                decisions ? total_ms / decisions : 0.0, max_ms);
    std::fflush(stdout);
    sums[0] += sum_l2 / 10.0;
    sums[1] += bins / 10.0;
    sums[2] += bins_bounded / 10.0;
    sums[3] += row.thesis;
  }
  std::printf("  sum       | %6.1f %8.1f %8.1f %8.1f   (goal <= 80)\n", sums[0], sums[1], sums[2],
              sums[3]);
  return 0;
}

}  // namespace
}  // namespace jp

int main(int argc, char** argv) {
  using namespace jp;
  Options o;
  for (int a = 1; a < argc; ++a) {
    auto next = [&] { return a + 1 < argc ? argv[++a] : nullptr; };
    const char* arg = argv[a];
    const char* v = nullptr;
    if (!std::strcmp(arg, "--pick-classes")) {
      o.pick_classes = true;
    } else if (!std::strcmp(arg, "--mpv")) {
      o.mpv = true;
    } else if (!std::strcmp(arg, "--mpv-only")) {
      o.mpv = true;
      o.picnic = false;
    } else if ((v = (!std::strcmp(arg, "--sets") ? next() : nullptr))) {
      o.sets = std::atoi(v);
    } else if ((v = (!std::strcmp(arg, "--orders") ? next() : nullptr))) {
      o.orders = std::atoi(v);
    } else if ((v = (!std::strcmp(arg, "--threads") ? next() : nullptr))) {
      o.threads = std::atoi(v);
    } else if ((v = (!std::strcmp(arg, "--budget-ms") ? next() : nullptr))) {
      o.budget_ms = std::atoi(v);
    } else if ((v = (!std::strcmp(arg, "--window-scale") ? next() : nullptr))) {
      o.window_scale = std::max(1, std::atoi(v));
    } else if ((v = (!std::strcmp(arg, "--nmax") ? next() : nullptr))) {
      o.nmax = std::atoi(v);
    } else if ((v = (!std::strcmp(arg, "--seed") ? next() : nullptr))) {
      o.seed = std::strtoull(v, nullptr, 10);
    } else if ((v = (!std::strcmp(arg, "--csv") ? next() : nullptr))) {
      o.csv = v;
    } else if ((v = (!std::strcmp(arg, "--mpv-dir") ? next() : nullptr))) {
      o.mpv_dir = v;
    } else {
      std::fprintf(stderr,
                   "usage: quasi_online_bench [--sets K] [--orders M] [--threads T] "
                   "[--budget-ms B] [--nmax N] [--mpv] [--mpv-only] [--seed S]\n");
      return 2;
    }
  }
  long invalid = 0;
  if (o.picnic) {
    if (int rc = Picnic(o, invalid); rc != 0) return rc;
  }
  if (o.mpv) {
    if (int rc = Mpv(o, invalid); rc != 0) return rc;
  }
  std::printf("plans failing the checker or the planner: %ld\n", invalid);
  return invalid == 0 ? 0 : 1;
}
