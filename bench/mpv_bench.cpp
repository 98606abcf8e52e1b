// Standard-instance benchmark: Jampack vs EP-FFD on the Martello-Pisinger-Vigo classes 1-8,
// n = 50..200 (10 instances each), fixed orientation (the literature setting) and free rotation,
// no support rule. Prints total bins per (class, n) against the sum of the L2 lower bounds and
// the mean time per instance; every plan is verified by the independent checker.
//
//   build/bench/mpv_bench [--mpv DIR] [--min-support F]
//
// Search mode: Jampack's improvement search (the BRKGA, core/planners/jampack/jampack_search.h)
// at wall budgets per instance, fixed orientation, seed 1: total bins per class, EP-FFD's and
// the L2 bound beside them (L2 for the stored instances only), mean wall and CPU time.
//
//   build/bench/mpv_bench --search [--budgets 0.1,1] [--threads 1,2] [--min-support F]
//       [--generated SEED] [--classes 1,4,5] [--sizes 50,100] [--instances 10] [--wall]
//
// Budgets are CPU seconds per thread by default (the search stops once the process used budget x
// threads CPU seconds; a loaded machine then still gives each instance its compute), wall
// seconds with --wall. --quality fast|balanced|best: instead of budgets, the automatic search of
// that quality (its deterministic work budget and wall stop); --placements P: exactly P decoder
// placements per instance (P / n decodes, no clock), for calibration in CPU time.
// --generated SEED: instances drawn by the MPV generator's rules (Martello, Pisinger, Vigo 2000;
// classes 1-5 item types, 6-8 uniform) from a seed of our own instead of the stored files (held
// out from tuning).
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/mpv_instances.h"
#include "core/check/checker.h"
#include "core/optimize.h"

using namespace jp;

namespace {

struct Cell {
  long bins = 0;
  double ms = 0;
};

struct Run {
  Planner planner;
  Rotation rotation;
  const char* name;
};

std::vector<double> NumberList(const char* text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) out.push_back(std::atof(part.c_str()));
  return out;
}

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One instance by the MPV generator's rules, fixed orientation.
Instance GeneratedMpv(int cls, int n, std::uint64_t seed, double min_support) {
  std::mt19937_64 rng(seed);
  auto draw = [&](long lo, long hi) {
    return std::uniform_int_distribution<long>(std::max(1L, lo), std::max(1L, hi))(rng);
  };
  const long side = cls == 6 ? 10 : cls == 7 ? 40 : 100;
  InstanceBuilder b;
  b.SetBin({{side, side, side}});
  for (int i = 0; i < n; ++i) {
    Dims d;
    if (cls == 6) {
      d = {draw(1, 10), draw(1, 10), draw(1, 10)};
    } else if (cls == 7) {
      d = {draw(1, 35), draw(1, 35), draw(1, 35)};
    } else if (cls == 8) {
      d = {draw(1, 100), draw(1, 100), draw(1, 100)};
    } else {
      int type = cls;
      if (std::uniform_real_distribution<double>(0, 1)(rng) >= 0.6) {
        do type = 1 + static_cast<int>(rng() % 5);
        while (type == cls);
      }
      const long W = side, half = side / 2, two_thirds = 2 * side / 3;
      switch (type) {
        case 1: d = {draw(1, half), draw(two_thirds, W), draw(two_thirds, W)}; break;
        case 2: d = {draw(two_thirds, W), draw(1, half), draw(two_thirds, W)}; break;
        case 3: d = {draw(two_thirds, W), draw(two_thirds, W), draw(1, half)}; break;
        case 4: d = {draw(half, W), draw(half, W), draw(half, W)}; break;
        default: d = {draw(1, half), draw(1, half), draw(1, half)}; break;
      }
    }
    b.AddItem({"i" + std::to_string(i), d, 1, 0, Rotation::kNone});
  }
  b.SetOptions({.min_support = min_support});
  return std::move(b).Build().value();
}

constexpr const char* kQualityName[] = {"fast", "balanced", "best"};  // in jp::Quality's order

struct SearchConfig {
  std::string dir;
  double min_support = 0;
  std::vector<double> budgets{0.1, 1};
  std::vector<double> threads{1, 2};
  std::vector<double> classes{1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<double> sizes{50, 100, 150, 200};
  int instances = 10;
  std::uint64_t generated = 0;  // 0: the stored instances
  bool cpu_clock = true;        // budgets in CPU seconds per thread (a loaded machine), else wall
  std::optional<Quality> quality;  // instead of budgets: the automatic search at this quality
  long placements = 0;  // instead of budgets: exactly this many decoder placements (calibration)
};

int SearchTable(const SearchConfig& cfg) {
  auto l2 = bench::ReadMpvL2(cfg.dir + "/bounds.txt");
  std::printf(
      "Jampack search (BRKGA, seed 1), fixed orientation, min_support %.2f, %s; bins summed over "
      "%d instances\n",
      cfg.min_support,
      cfg.generated ? ("generated instances, seed " + std::to_string(cfg.generated)).c_str()
                    : "stored MPV instances",
      cfg.instances);
  long invalid = 0;
  const std::vector<double> budgets =
      cfg.quality || cfg.placements ? std::vector<double>{0} : cfg.budgets;
  for (double budget_s : budgets) {
    for (double threads_d : cfg.threads) {
      const int threads = static_cast<int>(threads_d);
      long total = 0, total_ep = 0, total_l2 = 0, n50 = 0, n50_ep = 0, n50_l2 = 0, worse = 0;
      long count = 0;
      double wall = 0, cpu = 0;
      if (cfg.placements) {
        std::printf("\n%ld decoder placements per instance, %d thread(s)\n", cfg.placements,
                    threads);
      } else if (cfg.quality) {
        std::printf("\nquality %s (automatic budget), %d thread(s)\n",
                    std::string(kQualityName[static_cast<int>(*cfg.quality)]).c_str(), threads);
      } else {
        std::printf("\nbudget %.2f %s s per instance, %d thread(s)\n", budget_s,
                    cfg.cpu_clock ? "CPU (x threads)" : "wall", threads);
      }
      std::printf("%5s | %6s %6s %6s | %8s %8s\n", "class", "L2", "JP", "EP-FFD", "wall s",
                  "cpu s");
      for (double cls_d : cfg.classes) {
        const int cls = static_cast<int>(cls_d);
        long bins = 0, ep_bins = 0, sum_l2 = 0;
        double cls_wall = 0, cls_cpu = 0;
        int cls_count = 0;
        for (double n_d : cfg.sizes) {
          const int n = static_cast<int>(n_d);
          for (int i = 1; i <= cfg.instances; ++i) {
            std::optional<Instance> in;
            if (cfg.generated) {
              in = GeneratedMpv(cls, n, cfg.generated * 1'000'003 + cls * 10'007 + n * 101 + i,
                                cfg.min_support);
            } else {
              sum_l2 += l2[{cls, n, i}];
              in = bench::ReadMpvInstance(cfg.dir + "/class" + std::to_string(cls) + "/n" +
                                              std::to_string(n) + "_" + std::to_string(i) + ".txt",
                                          Rotation::kNone, cfg.min_support);
            }
            if (!in) {
              std::fprintf(stderr, "error: cannot read class %d n %d #%d\n", cls, n, i);
              return 2;
            }
            const double budget_cpu = budget_s * threads;
            Params params{.planner = Planner::kJampack, .threads = threads};
            params.jampack.search_orders = 1'000'000'000;  // the budget ends the search
            params.jampack.seed = 1;
            const double c0 = CpuSeconds();
            const auto t0 = std::chrono::steady_clock::now();
            std::optional<Solution> last;  // the best plan offered so far
            if (cfg.placements) {
              params.jampack.search_orders = static_cast<int>(std::max(1L, cfg.placements / n));
            } else if (cfg.quality) {
              params.jampack.search_orders = -1;
              params.jampack.quality = *cfg.quality;
            } else if (cfg.cpu_clock) {
              // The CPU the instance would have on an idle machine: budget x threads. Cancelling
              // loses the result, so the best plan is the last one offered.
              params.time_budget =
                  std::chrono::milliseconds(static_cast<long>(budget_s * 20'000 + 0.5));
              params.new_solution = [&](const Solution& plan) { last = plan; };
              params.progress = [&](std::int64_t, std::int64_t) {
                return CpuSeconds() - c0 < budget_cpu;
              };
            } else {
              params.time_budget =
                  std::chrono::milliseconds(static_cast<long>(budget_s * 1000 + 0.5));
            }
            Result<Solution> s = Optimize(*in, params);
            const double w =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const double c = CpuSeconds() - c0;
            if (!s.ok() && s.status().code() == StatusCode::kCancelled && last) s = *last;
            Result<Solution> ep = Optimize(*in, {.planner = Planner::kEpFfd});
            if (!s.ok() || !ep.ok()) {
              std::fprintf(stderr, "error: class %d n %d #%d: %s\n", cls, n, i,
                           (!s.ok() ? s.status() : ep.status()).ToString().c_str());
              return 1;
            }
            if (!CheckPlan(*in, *s).ok()) ++invalid;
            const long b = static_cast<long>(s->bins.size());
            const long e = static_cast<long>(ep->bins.size());
            bins += b;
            ep_bins += e;
            worse += b > e;
            cls_wall += w;
            cls_cpu += c;
            ++cls_count;
            if (n == 50 && cls != 2 && cls != 3) {
              n50 += b;
              n50_ep += e;
              if (!cfg.generated) n50_l2 += l2[{cls, n, i}];
            }
          }
        }
        std::printf("%5d | %6ld %6ld %6ld | %8.3f %8.3f\n", cls, sum_l2, bins, ep_bins,
                    cls_wall / cls_count, cls_cpu / cls_count);
        total += bins;
        total_ep += ep_bins;
        total_l2 += sum_l2;
        wall += cls_wall;
        cpu += cls_cpu;
        count += cls_count;
      }
      std::printf("total | %6ld %6ld %6ld | %8.3f %8.3f  (published: BRKGA 9772 over all 320)\n",
                  total_l2, total, total_ep, wall / count, cpu / count);
      std::printf("n = 50, classes 1,4-8: L2 %ld, JP %ld, EP-FFD %ld  (published: BRKGA 774)\n",
                  n50_l2, n50, n50_ep);
      std::printf("instances where JP used more bins than EP-FFD: %ld of %ld\n", worse, count);
      std::fflush(stdout);
    }
  }
  std::printf("invalid plans: %ld\n", invalid);
  return invalid == 0 ? 0 : 1;
}

int PortfolioTable(const std::string& dir, double min_support) {
  auto l2 = bench::ReadMpvL2(dir + "/bounds.txt");
  if (l2.empty()) {
    std::fprintf(stderr, "error: cannot read %s/bounds.txt\n", dir.c_str());
    return 2;
  }
  const Run runs[] = {{Planner::kJampack, Rotation::kNone, "JP none"},
                      {Planner::kEpFfd, Rotation::kNone, "EP none"},
                      {Planner::kJampack, Rotation::kAny, "JP any"},
                      {Planner::kEpFfd, Rotation::kAny, "EP any"}};
  constexpr int kRuns = 4;
  long total_l2 = 0, total[kRuns] = {}, n50[kRuns] = {}, n50_l2 = 0;
  long checked = 0, invalid = 0;
  std::vector<std::string> jp_not_better;

  std::printf("min_support %.2f; bins summed over 10 instances; ms = mean time per instance\n",
              min_support);
  std::printf("%5s %4s %5s | %8s %8s %8s %8s | %8s %8s %8s %8s\n", "class", "n", "L2", runs[0].name,
              runs[1].name, runs[2].name, runs[3].name, "ms", "ms", "ms", "ms");
  for (int cls = 1; cls <= 8; ++cls) {
    long cls_bins[kRuns] = {};
    for (int n : {50, 100, 150, 200}) {
      Cell cell[kRuns];
      long sum_l2 = 0;
      for (int i = 1; i <= 10; ++i) {
        sum_l2 += l2[{cls, n, i}];
        const std::string path = dir + "/class" + std::to_string(cls) + "/n" + std::to_string(n) +
                                 "_" + std::to_string(i) + ".txt";
        for (int r = 0; r < kRuns; ++r) {
          std::optional<Instance> in = bench::ReadMpvInstance(path, runs[r].rotation, min_support);
          if (!in) {
            std::fprintf(stderr, "error: cannot read %s\n", path.c_str());
            return 2;
          }
          auto t0 = std::chrono::steady_clock::now();
          Result<Solution> s = Optimize(*in, {.planner = runs[r].planner});
          cell[r].ms +=
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
          if (!s.ok()) {
            std::fprintf(stderr, "error: %s on %s: %s\n", runs[r].name, path.c_str(),
                         s.status().ToString().c_str());
            return 1;
          }
          ++checked;
          CheckReport report = CheckPlan(*in, *s);
          if (!report.ok()) {
            ++invalid;
            std::fprintf(stderr, "INVALID %s %s: %s\n", runs[r].name, path.c_str(),
                         report.violations[0].c_str());
          }
          cell[r].bins += static_cast<long>(s->bins.size());
        }
      }
      std::printf("%5d %4d %5ld | %8ld %8ld %8ld %8ld | %8.2f %8.2f %8.2f %8.2f\n", cls, n, sum_l2,
                  cell[0].bins, cell[1].bins, cell[2].bins, cell[3].bins, cell[0].ms / 10,
                  cell[1].ms / 10, cell[2].ms / 10, cell[3].ms / 10);
      total_l2 += sum_l2;
      for (int r = 0; r < kRuns; ++r) {
        total[r] += cell[r].bins;
        cls_bins[r] += cell[r].bins;
      }
      if (n == 50 && cls != 2 && cls != 3) {
        n50_l2 += sum_l2;
        for (int r = 0; r < kRuns; ++r) n50[r] += cell[r].bins;
      }
    }
    if (cls_bins[0] >= cls_bins[1])
      jp_not_better.push_back("class " + std::to_string(cls) + " (none)");
    if (cls_bins[2] >= cls_bins[3])
      jp_not_better.push_back("class " + std::to_string(cls) + " (any)");
    std::printf(
        "      class %d total | %8ld %8ld %8ld %8ld | Jampack vs EP-FFD: none %+.2f%%, any "
        "%+.2f%%\n",
        cls, cls_bins[0], cls_bins[1], cls_bins[2], cls_bins[3],
        100.0 * (cls_bins[0] - cls_bins[1]) / cls_bins[1],
        100.0 * (cls_bins[2] - cls_bins[3]) / cls_bins[3]);
  }
  std::printf(
      "\nall classes, all n: L2 %ld | %s %ld, %s %ld, %s %ld, %s %ld  (published: BRKGA 9772)\n",
      total_l2, runs[0].name, total[0], runs[1].name, total[1], runs[2].name, total[2],
      runs[3].name, total[3]);
  std::printf(
      "n = 50, classes 1,4-8: L2 %ld | %s %ld, %s %ld, %s %ld, %s %ld  (published: EP-FFD 790, "
      "BRKGA 774)\n",
      n50_l2, runs[0].name, n50[0], runs[1].name, n50[1], runs[2].name, n50[2], runs[3].name,
      n50[3]);
  std::printf("EP-FFD (none) vs published 790: %+.2f%%\n", 100.0 * (n50[1] - 790) / 790.0);
  std::printf("plans checked: %ld, invalid: %ld\n", checked, invalid);
  std::printf("classes where Jampack is not better than EP-FFD: %s\n",
              jp_not_better.empty() ? "none" : "");
  for (const std::string& c : jp_not_better) std::printf("  %s\n", c.c_str());
  return invalid == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = JP_SHARED_DIR "/bench/mpv";
  double min_support = 0;
  bool search = false;
  SearchConfig cfg;
  for (int a = 1; a < argc; ++a) {
    const bool more = a + 1 < argc;
    if (!std::strcmp(argv[a], "--mpv") && more) {
      dir = argv[++a];
    } else if (!std::strcmp(argv[a], "--min-support") && more) {
      min_support = std::atof(argv[++a]);
    } else if (!std::strcmp(argv[a], "--search")) {
      search = true;
    } else if (!std::strcmp(argv[a], "--budgets") && more) {
      cfg.budgets = NumberList(argv[++a]);
    } else if (!std::strcmp(argv[a], "--threads") && more) {
      cfg.threads = NumberList(argv[++a]);
    } else if (!std::strcmp(argv[a], "--classes") && more) {
      cfg.classes = NumberList(argv[++a]);
    } else if (!std::strcmp(argv[a], "--sizes") && more) {
      cfg.sizes = NumberList(argv[++a]);
    } else if (!std::strcmp(argv[a], "--instances") && more) {
      cfg.instances = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--quality") && more) {
      const std::string name = argv[++a];
      for (int q = 0; q < 3; ++q) {
        if (name == kQualityName[q]) cfg.quality = static_cast<Quality>(q);
      }
      if (!cfg.quality) {
        std::fprintf(stderr, "--quality: must be one of fast, balanced, best\n");
        return 2;
      }
    } else if (!std::strcmp(argv[a], "--placements") && more) {
      cfg.placements = std::atol(argv[++a]);
    } else if (!std::strcmp(argv[a], "--wall")) {
      cfg.cpu_clock = false;
    } else if (!std::strcmp(argv[a], "--generated") && more) {
      cfg.generated = std::strtoull(argv[++a], nullptr, 10);
    } else {
      std::fprintf(stderr,
                   "usage: mpv_bench [--mpv DIR] [--min-support F] [--search [--budgets S,..] "
                   "[--threads T,..] [--classes C,..] [--sizes N,..] [--instances K] "
                   "[--generated SEED] [--wall | --quality Q | --placements P]]\n");
      return 2;
    }
  }
  if (!search) return PortfolioTable(dir, min_support);
  cfg.dir = dir;
  cfg.min_support = min_support;
  return SearchTable(cfg);
}
