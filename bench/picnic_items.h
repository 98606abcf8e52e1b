// The grocery items of ../shared/data/picnic_items.csv (the quasi-online thesis's item set),
// for the heightmap and quasi-online benchmarks. Columns: ..., name (3rd), x, y, z (mm), and
// optionally pick_sequence (7th).
#pragma once

#include <cstdlib>
#include <fstream>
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

}  // namespace jp::bench
