// Layer stacking (the paper's Section III): pallets filled one after another. On each pallet:
// per height group as many full layers as possible (bases covering >= layer_fill of the deck),
// the full layers at the bottom (most covered lowest), then either the incomplete same-height
// layers (most covered lowest) until all remaining articles fit next to each other, which then
// form a last mixed layer, or (Variant::jampack_rest) Jampack for everything above the full
// layers. Whatever is still left is offered to Jampack on the same pallet before the next pallet
// starts over with the rest.
//
// Every placement is checked as it is made: inside the deck and below the bin's height, within
// max_weight, no overlap, min_support, and the order's stability filter (StabilityContext, the
// same as Jampack and EP-FFD use); a box that fails is left to the later stages. Placements come
// bottom up, so in strict mode each pallet's placement order is a top-down sequence.
#pragma once

#include <chrono>
#include <optional>
#include <vector>

#include "core/planners/layered/layer.h"
#include "core/planners/layered/variants.h"
#include "core/stability/stability_model.h"

namespace jp::layered {

using Deadline = std::chrono::steady_clock::time_point;  // max(): none

// The pallets for `articles` (all of them placed), or nullopt when the deadline passed first.
// The whole-order Jampack variant is not built here (layered.cpp).
std::optional<std::vector<PackedBin>> StackPallets(const StabilityContext& stability,
                                                   const std::vector<Article>& articles,
                                                   const Variant& variant,
                                                   const LayeredParams& params, Deadline deadline);

}  // namespace jp::layered
