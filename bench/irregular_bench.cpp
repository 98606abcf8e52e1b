// Irregular items (issue 10, thesis 002 §3-1-4, Appendix B): random sets of N = 5..20 synthetic
// shapes (cylinders, spheres, L-blocks, tori; one unit each) voxelized at 6.7 mm, planned by the
// heightmap planner in the thesis's container (500 x 340 x 160 mm) at the support and com
// levels. Every plan goes through the checker (voxel overlap, support, com, sequence); the
// table counts the plans it passed, the share of sets packed into one bin, the units left
// unpacked, and the time per item (voxel models apart: their build time is its own column).
//   build/bench/irregular_bench [--sets K] [--seed S] [--voxel MM]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/shape/voxelize.h"

namespace jp {
namespace {

constexpr double kTicksPerMm = 10;

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A random primitive, dimensions in mm (then ticks).
Primitive RandomPrimitive(std::mt19937& rng, int kind) {
  auto mm = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng) * kTicksPerMm;
  };
  Primitive p;
  switch (kind) {
    case 0:
      p.kind = PrimitiveKind::kCylinder;
      p.radius = mm(20, 55);
      p.height = mm(30, 140);
      break;
    case 1:
      p.kind = PrimitiveKind::kSphere;
      p.radius = mm(20, 50);
      break;
    case 2:
      p.kind = PrimitiveKind::kLBlock;
      p.size = {mm(50, 120), mm(30, 80), mm(50, 120)};
      p.thickness = mm(15, 30);
      break;
    default:
      p.kind = PrimitiveKind::kTorus;
      p.radius = mm(30, 60);
      p.tube = p.radius * std::uniform_real_distribution<double>(0.2, 0.5)(rng);
      break;
  }
  return p;
}

struct Row {
  int sets = 0, valid = 0, one_bin = 0;
  std::int64_t items = 0, unpacked = 0, bins = 0;
  double plan_ms = 0, max_ms_per_item = 0, model_ms = 0;
};

}  // namespace
}  // namespace jp

int main(int argc, char** argv) {
  using namespace jp;
  int sets = 20;
  unsigned seed = 1;
  double voxel_mm = 6.7;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--sets")) sets = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed")) seed = static_cast<unsigned>(std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--voxel")) voxel_mm = std::atof(argv[i + 1]);
  }
  const Length voxel = static_cast<Length>(voxel_mm * kTicksPerMm + 0.5);
  const Dims bin{5000, 3400, 1600};
  std::printf(
      "| level | N | sets | checker passed | one bin | unpacked units | mean bins "
      "| mean ms / item | max ms / item | model ms / item |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (StabilityLevel level : {StabilityLevel::kSupport, StabilityLevel::kCom}) {
    for (int n : {5, 10, 15, 20}) {
      std::mt19937 rng(seed * 1000 + n);
      Row row;
      for (int s = 0; s < sets; ++s) {
        InstanceBuilder builder;
        builder.SetBin({bin});
        PackingOptions options;
        options.stability.level = level;
        builder.SetOptions(options);
        const auto m0 = std::chrono::steady_clock::now();
        for (int k = 0; k < n; ++k) {
          const Primitive p = RandomPrimitive(rng, static_cast<int>(rng() % 4));
          Result<Shape> shape = BuildShape(PrimitiveSource(p), voxel);
          if (!shape.ok()) {
            std::fprintf(stderr, "shape: %s\n", shape.status().message().c_str());
            return 1;
          }
          ItemType item{"s" + std::to_string(k), shape->poses[0].Extent(voxel), 1, 0,
                        Rotation::kNone};
          item.shape = std::make_shared<const Shape>(std::move(shape).value());
          builder.AddItem(std::move(item));
        }
        row.model_ms += Ms(m0);
        Result<Instance> in = std::move(builder).Build();
        if (!in.ok()) {
          std::fprintf(stderr, "instance: %s\n", in.status().message().c_str());
          return 1;
        }
        Params params;
        params.planner = Planner::kHeightmap;
        const auto t0 = std::chrono::steady_clock::now();
        Result<Solution> plan = Optimize(*in, params);
        const double ms = Ms(t0);
        if (!plan.ok()) {
          std::fprintf(stderr, "plan: %s\n", plan.status().message().c_str());
          return 1;
        }
        const CheckReport report = CheckPlan(*in, *plan);
        if (!report.ok()) std::fprintf(stderr, "checker: %s\n", report.violations[0].c_str());
        std::int64_t unpacked = 0;
        for (const Unpacked& u : plan->unpacked) unpacked += u.quantity;
        ++row.sets;
        row.valid += report.ok();
        row.one_bin += plan->bins.size() == 1 && unpacked == 0;
        row.unpacked += unpacked;
        row.bins += static_cast<std::int64_t>(plan->bins.size());
        row.items += n;
        row.plan_ms += ms;
        row.max_ms_per_item = std::max(row.max_ms_per_item, ms / n);
      }
      std::printf("| %s | %d | %d | %d | %d %% | %lld | %.2f | %.2f | %.2f | %.2f |\n",
                  level == StabilityLevel::kSupport ? "support" : "com", n, row.sets, row.valid,
                  100 * row.one_bin / std::max(row.sets, 1), static_cast<long long>(row.unpacked),
                  static_cast<double>(row.bins) / std::max(row.sets, 1),
                  row.plan_ms / static_cast<double>(row.items), row.max_ms_per_item,
                  row.model_ms / static_cast<double>(row.items));
      std::fflush(stdout);
    }
  }
  return 0;
}
