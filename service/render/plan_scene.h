// One bin of a plan document (as `jampacker pack` writes it and GET /v1/jobs/{id} returns it in
// "result") as a render::Scene. Only what a picture needs is read (bins[k].size and its
// placements' sku, unit, position, size, sequence), so a plan is drawn without its order; the
// checker, not this, says whether the plan is valid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include <nlohmann/json_fwd.hpp>

#include "api/order_json.h"
#include "service/render/render.h"

namespace jp::render {

// Coordinates a picture accepts, in the plan's units (the order contract allows 10⁶).
inline constexpr double kMaxPlanCoordinate = 1e9;

struct PlanScene {
  std::size_t bins = 0;          // the plan's bins, when its "bins" array was read
  bool no_such_bin = false;      // `bin` is not in [0, bins)
  std::optional<Scene> scene;    // nullopt: no_such_bin, or see errors
  api::ValidationErrors errors;  // pointers into the plan document
};

PlanScene ReadPlanScene(const nlohmann::json& plan, std::int64_t bin);

}  // namespace jp::render
