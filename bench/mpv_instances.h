// Reader for the Martello-Pisinger-Vigo instance files of ../shared/bench/mpv (benchmarks only).
#pragma once

#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>

#include "core/model/instance.h"

namespace jp::bench {

// Line 1: "n W H D"; then n lines "w h d". Mapped to x, y, z in that order.
inline std::optional<Instance> ReadMpvInstance(const std::string& path, Rotation rotation,
                                               double min_support) {
  std::ifstream in(path);
  long n = 0, W = 0, H = 0, D = 0;
  if (!(in >> n >> W >> H >> D)) return std::nullopt;
  InstanceBuilder b;
  b.SetBin({{W, H, D}});
  for (long i = 0; i < n; ++i) {
    long w, h, d;
    if (!(in >> w >> h >> d)) return std::nullopt;
    b.AddItem({"i" + std::to_string(i), {w, h, d}, 1, 0, rotation});
  }
  b.SetOptions({.min_support = min_support});
  Result<Instance> r = std::move(b).Build();
  if (!r.ok()) return std::nullopt;
  return std::move(r).value();
}

// bounds.txt: "class n i L0 x L1 y L2 z H h" -> L2 per (class, n, i).
inline std::map<std::tuple<int, int, int>, int> ReadMpvL2(const std::string& path) {
  std::map<std::tuple<int, int, int>, int> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    int c, n, i, l0, l1, l2, h;
    std::string t0, t1, t2, th;
    if (ls >> c >> n >> i >> t0 >> l0 >> t1 >> l1 >> t2 >> l2 >> th >> h) out[{c, n, i}] = l2;
  }
  return out;
}

}  // namespace jp::bench
