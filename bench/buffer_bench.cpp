// Planning-buffer cost: bins of Jampack and EP-FFD on the Martello-Pisinger-Vigo classes 1-8 at
// options.buffer 0, 0.05 and 0.1 (docs/planners.md, "Planning buffer"), fixed orientation and
// free rotation, no support rule; every plan is verified by the independent checker (which checks
// the buffer too). `--plans` instead prints every placement of the buffer-0 plans, for a
// before/after diff of a change that must not alter them.
//
//   build/bench/buffer_bench [--mpv DIR] [--n N] [--instances K] [--search-orders S] [--plans]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench/mpv_instances.h"
#include "core/check/checker.h"
#include "core/optimize.h"

using namespace jp;

namespace {

// The MPV instance with `buffer` set (the reader gives the literature's options).
std::optional<Instance> WithBuffer(const Instance& in, double buffer) {
  InstanceBuilder b;
  b.SetBin(in.bin());
  for (const ItemType& item : in.items()) b.AddItem(item);
  PackingOptions options = in.options();
  options.buffer = buffer;
  b.SetOptions(options);
  Result<Instance> r = std::move(b).Build();
  if (!r.ok()) return std::nullopt;
  return std::move(r).value();
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = JP_SHARED_DIR "/bench/mpv";
  int n = 50, instances = 10, search_orders = -1;
  bool plans = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--mpv") && a + 1 < argc) {
      dir = argv[++a];
    } else if (!std::strcmp(argv[a], "--n") && a + 1 < argc) {
      n = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--instances") && a + 1 < argc) {
      instances = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--search-orders") && a + 1 < argc) {
      search_orders = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--plans")) {
      plans = true;
    } else {
      std::fprintf(stderr,
                   "usage: buffer_bench [--mpv DIR] [--n N] [--instances K] [--search-orders S] "
                   "[--plans]\n");
      return 2;
    }
  }
  const double buffers[] = {0, 0.05, 0.1};
  const Planner planners[] = {Planner::kJampack, Planner::kEpFfd};
  const Rotation rotations[] = {Rotation::kNone, Rotation::kAny};
  long checked = 0, invalid = 0;
  long total[2][2][3] = {};
  long total_unpacked[2][2][3] = {};
  if (!plans) {
    std::printf("n %d, %d instances per class, min_support 0, Jampack search_orders %d\n", n,
                instances, search_orders);
    std::printf("bins (units unpacked: no reservation fits an empty bin), buffer 0 / 0.05 / 0.1\n");
    std::printf("%5s | %-8s %11s %11s %11s | %11s %11s %11s | %7s\n", "class", "rotation", "JP 0",
                "JP .05", "JP .1", "EP 0", "EP .05", "EP .1", "ms");
  }
  for (int cls = 1; cls <= 8; ++cls) {
    for (int r = 0; r < 2; ++r) {
      long bins[2][3] = {};
      long unpacked[2][3] = {};
      double ms = 0;
      for (int i = 1; i <= instances; ++i) {
        const std::string path = dir + "/class" + std::to_string(cls) + "/n" + std::to_string(n) +
                                 "_" + std::to_string(i) + ".txt";
        std::optional<Instance> base = bench::ReadMpvInstance(path, rotations[r], 0);
        if (!base) {
          std::fprintf(stderr, "error: cannot read %s\n", path.c_str());
          return 2;
        }
        for (int p = 0; p < 2; ++p) {
          for (int b = 0; b < 3; ++b) {
            if (plans && b > 0) continue;
            std::optional<Instance> in = WithBuffer(*base, buffers[b]);
            if (!in) return 2;
            Params params;
            params.planner = planners[p];
            params.jampack.search_orders = search_orders;
            const auto t0 = std::chrono::steady_clock::now();
            Result<Solution> s = Optimize(*in, params);
            ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                      .count();
            if (!s.ok()) {
              std::fprintf(stderr, "error on %s: %s\n", path.c_str(),
                           s.status().ToString().c_str());
              return 1;
            }
            ++checked;
            const CheckReport report = CheckPlan(*in, *s);
            if (!report.ok()) {
              ++invalid;
              std::fprintf(stderr, "INVALID %s buffer %.2f: %s\n", path.c_str(), buffers[b],
                           report.violations[0].c_str());
            }
            bins[p][b] += static_cast<long>(s->bins.size());
            for (const Unpacked& u : s->unpacked) unpacked[p][b] += u.quantity;
            if (plans) {
              std::printf("%s planner %d rotation %d bins %zu\n", path.c_str(), p, r,
                          s->bins.size());
              for (const PackedBin& bin : s->bins) {
                for (const Placement& q : bin.placements) {
                  std::printf(" %d %lld %lld %lld %lld %lld %lld %lld %d %.9g\n", q.item,
                              static_cast<long long>(q.unit), static_cast<long long>(q.position.x),
                              static_cast<long long>(q.position.y),
                              static_cast<long long>(q.position.z),
                              static_cast<long long>(q.size[0]), static_cast<long long>(q.size[1]),
                              static_cast<long long>(q.size[2]), q.sequence, q.support);
                }
              }
            }
          }
        }
      }
      for (int p = 0; p < 2; ++p) {
        for (int b = 0; b < 3; ++b) {
          total[p][r][b] += bins[p][b];
          total_unpacked[p][r][b] += unpacked[p][b];
        }
      }
      if (!plans) {
        std::printf("%5d | %-8s", cls, r == 0 ? "none" : "any");
        for (int p = 0; p < 2; ++p) {
          for (int b = 0; b < 3; ++b) std::printf(" %5ld (%3ld)", bins[p][b], unpacked[p][b]);
          std::printf(" |");
        }
        std::printf(" %7.1f\n", ms / instances);
      }
    }
  }
  if (!plans) {
    for (int r = 0; r < 2; ++r) {
      std::printf("total | %-8s", r == 0 ? "none" : "any");
      for (int p = 0; p < 2; ++p) {
        for (int b = 0; b < 3; ++b) {
          std::printf(" %5ld (%3ld)", total[p][r][b], total_unpacked[p][r][b]);
        }
        std::printf(" |");
      }
      std::printf("\n");
    }
    std::printf("plans checked: %ld, invalid: %ld\n", checked, invalid);
  }
  return invalid == 0 ? 0 : 1;
}
