// The grocery items of ../shared/data/picnic_items.csv (the quasi-online thesis's item set),
// for the heightmap and quasi-online benchmarks. Columns: ..., name (3rd), x, y, z (mm), and
// optionally pick_sequence (7th).
#pragma once

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/model/geometry.h"

namespace jp::bench {

struct CsvItem {
  std::string name;
  Dims size;
  int pick_class = 0;  // pick_sequence, 1 (first, lowest) .. 5; 0 when the column is absent
};

inline std::vector<CsvItem> ReadPicnic(const std::string& path) {
  std::vector<CsvItem> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (f.size() < 6) continue;
    out.push_back({f[2],
                   {std::stol(f[3]), std::stol(f[4]), std::stol(f[5])},
                   f.size() > 6 ? std::atoi(f[6].c_str()) : 0});
  }
  return out;
}

// One random item set: the catalogue's indices shuffled (a set of N is the first N). Both
// benchmarks draw their sets through this, so that one seed gives them the same sets.
inline std::vector<int> ShuffledPicnic(std::size_t catalogue_size, std::mt19937_64& rng) {
  std::vector<int> pick(catalogue_size);
  for (std::size_t i = 0; i < pick.size(); ++i) pick[i] = static_cast<int>(i);
  std::shuffle(pick.begin(), pick.end(), rng);
  return pick;
}

}  // namespace jp::bench
