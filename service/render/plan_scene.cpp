#include "service/render/plan_scene.h"

#include <cmath>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "api/json_fields.h"

namespace jp::render {
namespace {

constexpr int kMaxErrors = 20;

std::optional<std::array<double, 3>> Coordinates(api::FieldReader& r, const nlohmann::json& v,
                                                 const std::string& at, bool positive) {
  std::optional<std::array<double, 3>> t = r.Triple(v, at);
  if (!t) return std::nullopt;
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    const double x = (*t)[i];
    if (std::fabs(x) > kMaxPlanCoordinate || (positive && !(x > 0))) {
      r.Fail(at + "/" + std::to_string(i),
             positive ? "must be > 0 and at most 1e9" : "must be from -1e9 to 1e9");
      ok = false;
    }
  }
  return ok ? t : std::nullopt;
}

}  // namespace

PlanScene ReadPlanScene(const nlohmann::json& plan, std::int64_t bin) {
  PlanScene out;
  api::FieldReader r(&out.errors, kMaxErrors);
  if (!r.Object(plan, "")) return r.Finish(), out;
  const nlohmann::json* bins = r.Member(plan, "bins", "/bins", true);
  if (!bins) return r.Finish(), out;
  if (!bins->is_array()) {
    r.Fail("/bins", "must be an array");
    return r.Finish(), out;
  }
  out.bins = bins->size();
  if (bin < 0 || static_cast<std::uint64_t>(bin) >= bins->size()) {
    out.no_such_bin = true;
    return out;
  }
  const std::string at = "/bins/" + std::to_string(bin);
  const nlohmann::json& b = (*bins)[static_cast<std::size_t>(bin)];
  if (!r.Object(b, at)) return r.Finish(), out;
  Scene scene;
  if (const nlohmann::json* size = r.Member(b, "size", at + "/size", true)) {
    if (auto s = Coordinates(r, *size, at + "/size", true)) scene.bin_size = *s;
  }
  const nlohmann::json* placements = r.Member(b, "placements", at + "/placements", true);
  if (placements && !placements->is_array()) r.Fail(at + "/placements", "must be an array");
  if (placements && placements->is_array()) {
    scene.boxes.reserve(placements->size());
    for (std::size_t i = 0; i < placements->size(); ++i) {
      const std::string p_at = at + "/placements/" + std::to_string(i);
      const nlohmann::json& p = (*placements)[i];
      if (!r.Object(p, p_at)) continue;
      SceneBox box;
      auto need = [&](const char* key) { return r.Member(p, key, p_at + "/" + key, true); };
      if (const nlohmann::json* v = need("sku")) {
        if (auto s = r.String(*v, p_at + "/sku")) box.sku = std::move(*s);
      }
      if (const nlohmann::json* v = need("unit")) {
        if (auto u = r.Integer(*v, p_at + "/unit", 0, std::numeric_limits<std::int64_t>::max(),
                               "must be an integer >= 0")) {
          box.unit = *u;
        }
      }
      if (const nlohmann::json* v = need("position")) {
        if (auto c = Coordinates(r, *v, p_at + "/position", false)) box.position = *c;
      }
      if (const nlohmann::json* v = need("size")) {
        if (auto c = Coordinates(r, *v, p_at + "/size", true)) box.size = *c;
      }
      if (const nlohmann::json* v = need("sequence")) {
        if (auto s = r.Integer(*v, p_at + "/sequence", std::numeric_limits<int>::min(),
                               std::numeric_limits<int>::max(), "must be a 32-bit integer")) {
          box.sequence = static_cast<int>(*s);
        }
      }
      scene.boxes.push_back(std::move(box));
    }
  }
  r.Finish();
  if (r.failed()) return out;
  std::string order_id;
  if (auto it = plan.find("order_id"); it != plan.end() && it->is_string()) {
    order_id = it->get<std::string>();
  }
  scene.title = (order_id.empty() ? "" : order_id + ", ") + "bin " + std::to_string(bin) + " (" +
                std::to_string(out.bins) + (out.bins == 1 ? " bin)" : " bins)");
  out.scene = std::move(scene);
  return out;
}

}  // namespace jp::render
