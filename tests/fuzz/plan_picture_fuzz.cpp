// libFuzzer target: a plan document drawn as `jampacker render` and GET /v1/jobs/{id}/bins/{k}
// draw it (service/render/): JSON text with the nesting bound `render` uses, bin 0 as a scene
// (ReadPlanScene), then the SVG and the PNG at the smallest width. Invariants: a plan that gives
// no scene says why (or that it has no bin 0); a scene is drawn, or refused for a documented
// bound (kInvalidArgument), never an internal error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/json_text.h"
#include "service/render/plan_scene.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  jp::api::ValidationErrors errors;
  std::optional<nlohmann::json> plan =
      jp::api::ParseJsonText(text, jp::api::OrderLimits{}.max_depth, &errors);
  if (!plan) return 0;
  jp::render::PlanScene scene = jp::render::ReadPlanScene(*plan, 0);
  if (!scene.scene) {
    if (!scene.no_such_bin && scene.errors.errors.empty()) {
      jp::fuzz::Fail("plan without a scene and without a reason");
    }
    return 0;
  }
  for (jp::render::Format format : {jp::render::Format::kSvg, jp::render::Format::kPng}) {
    jp::Result<std::string> picture =
        jp::render::RenderPicture(*scene.scene, {jp::render::kMinWidth, -1}, format);
    if (!picture.ok() && picture.status().code() != jp::StatusCode::kInvalidArgument) {
      jp::fuzz::Fail("picture failed", picture.status().message());
    }
  }
  return 0;
}
