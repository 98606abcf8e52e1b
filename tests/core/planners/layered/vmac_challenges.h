// The VMAC (ICRA 2012) challenge orders, copied as tables from ../shared/data/vmac/
// Challenge{1,2}.order.xml (millimetres; weights there in grams, here kg) so core tests and
// bench/palletizing_bench.cpp can build them without an XML reader. One row per order line.
#pragma once

#include <string>
#include <vector>

#include "core/model/instance.h"

namespace jp::vmac_challenges {

struct Line {
  const char* article;
  Length length, width, height;  // mm
  double weight_kg;
  int quantity;  // barcodes
};

struct Challenge {
  const char* name;
  Length length, width, max_height;  // mm
  double max_weight_kg;
  std::vector<Line> lines;
};

inline Challenge Challenge1() {
  return {"Challenge1",
          431,
          330,
          406,
          166.667,
          {
              {"3130", 161, 80, 110, 0.5, 10},  {"3155", 161, 80, 110, 0.5, 10},
              {"3222", 161, 80, 110, 0.5, 5},   {"3660", 161, 80, 110, 0.5, 5},
              {"3685", 161, 80, 110, 0.5, 5},   {"8729", 161, 80, 110, 0.5, 3},
              {"9776", 161, 80, 110, 0.5, 3},   {"63340", 161, 80, 110, 0.5, 4},
              {"5866", 159, 106, 75, 0.5, 8},   {"5867", 159, 106, 75, 0.5, 8},
              {"5876", 159, 106, 75, 0.5, 8},   {"5877", 159, 106, 75, 0.5, 8},
              {"19519", 159, 106, 75, 0.5, 4},  {"19553", 159, 106, 75, 0.5, 4},
              {"31321", 159, 106, 75, 0.5, 4},  {"120068", 159, 106, 75, 0.5, 4},
              {"120084", 159, 106, 75, 0.5, 4}, {"32493", 159, 95, 93, 0.5, 5},
              {"33878", 159, 95, 93, 0.5, 5},   {"61694", 159, 95, 93, 0.5, 5},
              {"61695", 159, 95, 93, 0.5, 5},   {"61696", 159, 95, 93, 0.5, 3},
              {"61697", 159, 95, 93, 0.5, 3},   {"69470", 159, 95, 93, 0.5, 3},
              {"80831", 159, 95, 93, 0.5, 2},   {"101640", 159, 95, 93, 0.5, 2},
              {"122438", 159, 95, 93, 0.5, 2},  {"88311", 144, 95, 74, 0.5, 1},
              {"89710", 144, 95, 74, 0.5, 10},  {"92746", 144, 95, 74, 0.5, 10},
              {"92747", 144, 95, 74, 0.5, 10},  {"92748", 144, 95, 74, 0.5, 5},
              {"95206", 144, 95, 74, 0.5, 5},   {"95207", 144, 95, 74, 0.5, 5},
              {"95208", 144, 95, 74, 0.5, 5},   {"95209", 144, 95, 74, 0.5, 5},
              {"101270", 144, 95, 74, 0.5, 3},  {"101271", 144, 95, 74, 0.5, 3},
              {"101272", 144, 95, 74, 0.5, 3},  {"102584", 144, 95, 74, 0.5, 3},
              {"102585", 144, 95, 74, 0.5, 2},  {"106515", 144, 95, 74, 0.5, 1},
              {"106551", 144, 95, 74, 0.5, 1},  {"122302", 144, 95, 74, 0.5, 1},
              {"16788", 90, 67, 82, 0.5, 2},    {"16789", 90, 67, 82, 0.5, 2},
              {"16791", 90, 67, 82, 0.5, 3},    {"17207", 90, 67, 82, 0.5, 3},
              {"19117", 90, 67, 82, 0.5, 4},    {"19459", 90, 67, 82, 0.5, 4},
              {"83774", 132, 43, 41, 0.5, 2},   {"83775", 132, 43, 41, 0.5, 2},
              {"83776", 132, 43, 41, 0.5, 4},   {"83777", 132, 43, 41, 0.5, 4},
              {"83779", 132, 43, 41, 0.5, 2},   {"83780", 132, 43, 41, 0.5, 2},
              {"83782", 132, 43, 41, 0.5, 2},   {"109775", 132, 66, 41, 0.5, 3},
              {"109776", 132, 66, 41, 0.5, 2},  {"109778", 132, 66, 41, 0.5, 1},
          }};  // 247 boxes
}

inline Challenge Challenge2() {
  return {"Challenge2",
          406,
          305,
          406,
          166.667,
          {
              {"83774", 132, 43, 41, 0.5, 10},
              {"83775", 132, 43, 41, 0.5, 10},
              {"83776", 132, 43, 41, 0.5, 10},
              {"83777", 132, 43, 41, 0.5, 10},
              {"91949", 86, 43, 41, 0.5, 15},
              {"91950", 86, 43, 41, 0.5, 15},
              {"91951", 86, 43, 41, 0.5, 6},
              {"93654", 86, 43, 41, 0.5, 6},
              {"16788", 90, 67, 82, 0.5, 10},
              {"16789", 90, 67, 82, 0.5, 10},
              {"16791", 90, 67, 82, 0.5, 5},
              {"17207", 90, 67, 82, 0.5, 5},
              {"109775", 132, 66, 41, 0.5, 3},
              {"109776", 132, 66, 41, 0.5, 3},
              {"109778", 132, 66, 41, 0.5, 3},
              {"109779", 132, 66, 41, 0.5, 3},
          }};  // 124 boxes
}

// The challenge as an order: a pallet (ticks = mm), upright articles, the given weights.
inline Instance MakeInstance(const Challenge& c, const PackingOptions& options = {}) {
  BinType bin;
  bin.size = {c.length, c.width, c.max_height};
  bin.max_weight = c.max_weight_kg;
  bin.kind = BinKind::kPallet;
  InstanceBuilder b;
  b.SetBin(bin).SetOptions(options);
  for (const Line& l : c.lines) {
    ItemType item;
    item.sku = l.article;
    item.size = {l.length, l.width, l.height};
    item.quantity = l.quantity;
    item.weight = l.weight_kg;
    item.rotation = Rotation::kUpright;
    b.AddItem(item);
  }
  return std::move(b).Build().value();
}

}  // namespace jp::vmac_challenges
