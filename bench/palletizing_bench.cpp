// Palletizing benchmark (issue 9): the layered planner (without its whole-order-Jampack variant)
// against Jampack and auto on the VMAC challenges (Challenge1, Challenge2; tables copied from
// ../shared/data/vmac/, tests/core/planners/layered/vmac_challenges.h) and on generated
// mixed-case pallet orders (three distributions on EUR 1200 x 800 and 1200 x 1000 pallets, 30-300
// cartons). Per planner and thread count: pallets, the mean VMAC score of the pallets
// (core/score/pallet_score.h), stack height of the first pallet, volume density, time, whether
// every plan passes the checker at the planned level, and which layered variants won.
//
//   build/bench/palletizing_bench [--orders N] [--threads 1,2] [--level support|equilibrium]
//       [--budget-ms B] [--only challenges|generated] [--planners layered,jampack,auto]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/planners/registry.h"
#include "core/score/pallet_score.h"
#include "tests/core/planners/layered/vmac_challenges.h"

using namespace jp;

namespace {

struct Config {
  int orders = 10;
  std::vector<int> threads{1, 2};
  StabilityLevel level = StabilityLevel::kEquilibrium;
  long budget_ms = 0;
  bool challenges = true, generated = true;
  std::vector<std::string> planners{"layered", "jampack", "auto"};
};

// Generated mixed-case orders: cartons standing upright, 80-350 kg/m^3.
struct Distribution {
  const char* name;
  Length pallet_x, pallet_y, height;
  // Footprints and heights: "modular" draws footprints from the EUR modular system and
  // heights from a short list (layer-friendly); "uniform" draws every edge uniformly.
  bool modular;
  int min_skus, max_skus;
};

const Distribution kDistributions[] = {
    {"eur-modular", 1200, 800, 1500, true, 3, 12},
    {"eur-uniform", 1200, 800, 1500, false, 5, 25},
    {"1200x1000-modular", 1200, 1000, 1500, true, 4, 16},
    {"1200x1000-uniform", 1200, 1000, 1500, false, 5, 25},
};

Instance MakeOrder(const Distribution& d, std::uint64_t seed, StabilityLevel level) {
  std::mt19937_64 rng(seed * 7919 + static_cast<std::uint64_t>(d.pallet_y));
  auto draw = [&](Length lo, Length hi) {
    return std::uniform_int_distribution<Length>(lo, hi)(rng);
  };
  const std::int64_t units = draw(30, 300);
  const int skus = static_cast<int>(draw(d.min_skus, d.max_skus));
  std::vector<std::int64_t> quantity(skus, 1);
  for (std::int64_t u = skus; u < units; ++u) ++quantity[rng() % skus];
  static const Dims kModular[] = {{600, 400, 0}, {400, 300, 0}, {300, 200, 0}, {400, 200, 0},
                                  {300, 400, 0}, {600, 200, 0}, {200, 150, 0}, {300, 300, 0}};
  static const Length kHeights[] = {120, 150, 200, 240, 250, 300, 350};
  BinType bin;
  bin.size = {d.pallet_x, d.pallet_y, d.height};
  bin.kind = BinKind::kPallet;
  InstanceBuilder b;
  PackingOptions options;
  options.stability.level = level;
  b.SetBin(bin).SetOptions(options);
  for (int k = 0; k < skus; ++k) {
    ItemType item;
    item.sku = "S";
    item.sku += std::to_string(k);
    item.quantity = quantity[k];
    if (d.modular) {
      item.size = kModular[rng() % std::size(kModular)];
      item.size[2] = kHeights[rng() % std::size(kHeights)];
    } else {
      item.size = {draw(150, 600), draw(100, 400), draw(80, 450)};
    }
    const double m3 = static_cast<double>(VolumeOf(item.size)) * 1e-9;
    item.weight = std::round(m3 * static_cast<double>(draw(80, 350)) * 10) / 10 + 0.1;
    item.rotation = Rotation::kUpright;
    b.AddItem(item);
  }
  return std::move(b).Build().value();
}

struct Run {
  std::size_t pallets = 0;
  double score = 0, height = 0, density = 0, ms = 0;
  bool ok = false;
  std::string variant;
  PalletScore first;  // the first pallet's score, every term
};

Run PlanOnce(const Instance& in, Planner planner, int threads, const Config& cfg) {
  Params params;
  params.planner = planner;
  params.threads = threads;
  params.time_budget = std::chrono::milliseconds(cfg.budget_ms);
  params.layered.whole_order_jampack = false;  // the goal's layered: without it
  const auto start = std::chrono::steady_clock::now();
  Result<Solution> plan = Optimize(in, params);
  Run r;
  r.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!plan.ok()) {
    std::fprintf(stderr, "plan failed: %s\n", plan.status().ToString().c_str());
    return r;
  }
  r.pallets = plan->bins.size();
  double sum = 0;
  for (std::size_t b = 0; b < plan->bins.size(); ++b) {
    const PalletScore s = ScorePallet(in, plan->bins[b], 0);
    sum += s.score;
    if (b == 0) {
      r.first = s;
      r.height = s.height;
      r.density = s.volume_density;
    }
  }
  r.score = plan->bins.empty() ? 0 : sum / static_cast<double>(plan->bins.size());
  const CheckReport report = CheckPlan(in, *plan);
  r.ok = report.ok() && plan->unpacked.empty();
  if (!report.ok()) std::fprintf(stderr, "check: %s\n", report.violations.front().c_str());
  r.variant = plan->variant;
  return r;
}

void Table(const char* title, const std::vector<Instance>& orders, const Config& cfg) {
  std::printf("\n%s (%zu orders)\n\n", title, orders.size());
  std::printf(
      "| planner | threads | pallets | mean score | height mm (1st) | density (1st) | "
      "mean ms | max ms | all pass |\n|---|---|---|---|---|---|---|---|---|\n");
  std::map<std::string, int> wins;
  std::vector<std::string> terms;
  for (const std::string& name : cfg.planners) {
    const Planner planner = FindPlanner(name)->planner;
    // Jampack's threads change nothing here (docs/planners.md): it runs on one.
    const bool threaded = planner == Planner::kLayered || planner == Planner::kAuto;
    for (int threads : threaded ? cfg.threads : std::vector<int>{1}) {
      Run sum;
      double max_ms = 0;
      bool all_ok = true;
      for (const Instance& in : orders) {
        const Run r = PlanOnce(in, planner, threads, cfg);
        sum.pallets += r.pallets;
        sum.score += r.score;
        sum.height += r.height;
        sum.density += r.density;
        sum.ms += r.ms;
        max_ms = std::max(max_ms, r.ms);
        all_ok = all_ok && r.ok;
        if (planner == Planner::kLayered && threads == cfg.threads.back()) ++wins[r.variant];
        if (orders.size() == 1 && (!threaded || threads == cfg.threads.front())) {
          const PalletScore& f = r.first;
          char line[512];
          std::snprintf(line, sizeof line,
                        "%s, first pallet: score %.4f, overhang %.3f, density %.4f, overlap %.4f, "
                        "connections %.3f -> %.4f, cog height %.4f, cog offset %.4f -> %.3f",
                        name.c_str(), f.score, f.overhang, f.volume_density, f.overlap_fraction,
                        f.connections_below_raw, f.connections_below, f.cog_inverse_relative_height,
                        f.cog_relative_offset_raw, f.cog_relative_offset);
          terms.push_back(line);
        }
      }
      const double n = static_cast<double>(orders.size());
      std::printf("| %s | %d | %zu | %.3f | %.0f | %.4f | %.0f | %.0f | %s |\n", name.c_str(),
                  threads, sum.pallets, sum.score / n, sum.height / n, sum.density / n, sum.ms / n,
                  max_ms, all_ok ? "yes" : "NO");
      std::fflush(stdout);
    }
  }
  for (const std::string& t : terms) std::printf("\n%s", t.c_str());
  if (!terms.empty()) std::printf("\n");
  if (!wins.empty()) {
    std::printf("\nlayered's winning variants:");
    for (const auto& [variant, count] : wins) std::printf(" %s (%d);", variant.c_str(), count);
    std::printf("\n");
  }
}

std::vector<int> IntList(const char* text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) out.push_back(std::atoi(part.c_str()));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Config cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--orders") {
      cfg.orders = std::atoi(value());
    } else if (arg == "--threads") {
      cfg.threads = IntList(value());
    } else if (arg == "--level") {
      const std::string v = value();
      cfg.level = v == "support" ? StabilityLevel::kSupport
                  : v == "com"   ? StabilityLevel::kCom
                                 : StabilityLevel::kEquilibrium;
    } else if (arg == "--budget-ms") {
      cfg.budget_ms = std::atol(value());
    } else if (arg == "--only") {
      const std::string v = value();
      cfg.challenges = v == "challenges";
      cfg.generated = v == "generated";
    } else if (arg == "--planners") {
      cfg.planners.clear();
      std::stringstream ss(value());
      std::string part;
      while (std::getline(ss, part, ',')) cfg.planners.push_back(part);
    } else {
      std::fprintf(stderr,
                   "usage: palletizing_bench [--orders N] [--threads 1,2] "
                   "[--level support|com|equilibrium] [--budget-ms B] "
                   "[--only challenges|generated] [--planners layered,jampack,auto]\n");
      return 2;
    }
  }
  for (const std::string& p : cfg.planners) {
    if (!FindPlanner(p)) {
      std::fprintf(stderr, "unknown planner %s\n", p.c_str());
      return 2;
    }
  }
  PackingOptions options;
  options.stability.level = cfg.level;
  if (cfg.challenges) {
    for (const auto& c : {vmac_challenges::Challenge1(), vmac_challenges::Challenge2()}) {
      Table(c.name, {vmac_challenges::MakeInstance(c, options)}, cfg);
    }
  }
  if (cfg.generated) {
    for (const Distribution& d : kDistributions) {
      std::vector<Instance> orders;
      for (int s = 1; s <= cfg.orders; ++s) orders.push_back(MakeOrder(d, s, cfg.level));
      char title[128];
      std::snprintf(title, sizeof title, "%s: %lld x %lld pallet, height %lld, 30-300 cartons",
                    d.name, static_cast<long long>(d.pallet_x), static_cast<long long>(d.pallet_y),
                    static_cast<long long>(d.height));
      Table(title, orders, cfg);
    }
  }
  return 0;
}
