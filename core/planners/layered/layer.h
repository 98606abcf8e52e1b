// Layers of the layered palletizer: the articles (units standing upright), their grouping by
// height, and one layer's arrangement on the pallet deck (the guillotine tree of guillotine.h,
// spread by spreading.h), in one of the paper's shapes: the pallet turned by quarter turns,
// whole or split into halves or quarters that start at the centre and are joined.
#pragma once

#include <cstdint>
#include <vector>

#include "core/model/instance.h"
#include "core/planners/layered/guillotine.h"
#include "core/planners/planner.h"

namespace jp::layered {

// One unit standing upright: its footprint as laid out (x, y) and its height. With a planning
// buffer (PackingOptions::buffer) the footprint is the unit's reservation (ReservedSize), the
// unit's own in real_length x real_width; layers are built from reservations.
struct Article {
  int item = 0;
  std::int64_t unit = 0;
  Length length = 0, width = 0, height = 0;
  bool may_turn = false;  // the footprint may turn 90 degrees (width x length)
  double weight = 0;
  Length real_length = 0, real_width = 0;  // last: aggregate initialisers keep their meaning
  Area area() const { return length * width; }
};

// Each unit upright: its given height if some allowed orientation keeps it and fits the deck and
// the bin's height, else the lowest allowed height that fits. Units must fit an empty bin.
std::vector<Article> MakeArticles(const Instance& instance, const std::vector<Unit>& units);

// Groups of article indices by height, tallest first: a group holds the articles within
// `tolerance` of its tallest. Within a group, indices keep their given order.
std::vector<std::vector<int>> GroupByHeight(const std::vector<Article>& articles,
                                            const std::vector<int>& which, Length tolerance);

enum class SortKey { kArea, kLongest, kWeight };
// Non-increasing by the key (ties: larger area, then the given order).
void SortArticles(const std::vector<Article>& articles, SortKey key, std::vector<int>& which);

enum class Split { kWhole, kHalves, kQuarters };

struct LayerShape {
  int pallet_turns = 0;  // quarter turns (0..3) of the pallet the layer is built on
  Split split = Split::kWhole;
  bool turn_articles = false;  // try each footprint turned 90 degrees first
  bool spread = true;
};

struct LayerBox {
  int article = 0;
  Rect rect;  // on the deck: x along the pallet's length (bin x), y along its width (bin y)
};

struct Layer {
  std::vector<LayerBox> boxes;
  Length height = 0;  // the tallest article's
  Area covered = 0;
  double weight = 0;
};

// As many of `candidates` (article indices, in insertion order) as fit one layer on a deck of
// `deck_x` x `deck_y`. Split shapes deal the articles out to their parts in turn (the k-th
// candidate tries part k mod parts first, then the others), each part built from the pallet's
// centre outward.
Layer BuildLayer(const std::vector<Article>& articles, const std::vector<int>& candidates,
                 Length deck_x, Length deck_y, const LayerShape& shape);

// The paper's remark on mass distribution: among the layer's boxes of the same article shape,
// the heaviest take the places nearest the deck's centre (the geometry does not change).
void HeavyTowardCentre(const std::vector<Article>& articles, Length deck_x, Length deck_y,
                       Layer& layer);

}  // namespace jp::layered
