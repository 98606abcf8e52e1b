#include "service/http/handlers_render.h"

#include <atomic>
#include <set>

#include <nlohmann/json.hpp>

#include "service/common/decimal.h"
#include "service/http/handlers_jobs.h"
#include "service/http/http_job_json.h"
#include "service/http/problem.h"
#include "service/render/plan_scene.h"

namespace jp::service {
namespace {

struct PictureQuery {
  render::PictureOptions options;
  std::vector<api::FieldError> errors;
};

// ?step= and ?width=, each at most once and not empty; other parameters are ignored (as on
// GET /v1/jobs). The step's upper bound (the bin's placements) is checked once the plan is read.
PictureQuery ReadQuery(const std::string& query) {
  PictureQuery out;
  std::vector<std::pair<std::string, std::string>> params;
  if (!ParseQuery(query, &params)) {
    out.errors.push_back({"/query", "bad % escape"});
    return out;
  }
  std::set<std::string> seen;
  for (const auto& [key, value] : params) {
    if (key != "step" && key != "width") continue;
    const std::string pointer = "/query/" + key;
    if (!seen.insert(key).second) {
      out.errors.push_back({pointer, "must be given at most once"});
    } else if (key == "step") {
      std::optional<std::int64_t> step = ParseDecimal(value, 0, INT64_MAX);
      if (step) {
        out.options.step = *step;
      } else {
        out.errors.push_back({pointer, "must be an integer >= 0"});
      }
    } else {
      std::optional<std::int64_t> width = ParseDecimal(value, render::kMinWidth, render::kMaxWidth);
      if (width) {
        out.options.width = static_cast<int>(*width);
      } else {
        out.errors.push_back({pointer, "must be an integer from " +
                                           std::to_string(render::kMinWidth) + " to " +
                                           std::to_string(render::kMaxWidth)});
      }
    }
  }
  return out;
}

std::atomic<std::int64_t> plan_bytes_in_flight{0};

}  // namespace

PlanBytesSlot::PlanBytesSlot(std::int64_t bytes) : bytes_(bytes) {
  const std::int64_t before = plan_bytes_in_flight.fetch_add(bytes_);
  held_ = before == 0 || before + bytes_ <= kMaxPlanBytesInFlight;
  if (!held_) plan_bytes_in_flight.fetch_sub(bytes_);
}

PlanBytesSlot::~PlanBytesSlot() {
  if (held_) plan_bytes_in_flight.fetch_sub(bytes_);
}

HttpResponse HandleGetBinPicture(const HandlerContext& ctx, const HttpRequest& request,
                                 const RouteMatch& match) {
  const std::string& id = match.job_id;
  const bool png = match.id == RouteId::kGetBinPng;
  std::optional<std::int64_t> bin = ParseDecimal(match.bin, 0, INT64_MAX);
  if (!bin) {
    return Problem(400, "bad-request", "invalid bin index",
                   {{"/path/k", "must be a bin index: a decimal integer >= 0"}});
  }
  PictureQuery query = ReadQuery(request.query);
  if (!query.errors.empty()) {
    return Problem(400, "bad-request", "invalid query parameters", query.errors);
  }
  HttpResponse problem;
  Result<Job> job = GetPlannedJob(ctx, id, "pictures", &problem);
  if (!job.ok()) return problem;
  // The same ETag for the same job version and picture: a screen that polls gets 304s.
  std::string etag = JobEtag(*job);  // "id.version" -> "id.version.bin0.-1.800.png"
  etag.insert(etag.size() - 1, ".bin" + std::to_string(*bin) + "." +
                                   std::to_string(query.options.step) + "." +
                                   std::to_string(query.options.width) + (png ? ".png" : ".svg"));
  if (std::optional<HttpResponse> not_modified = NotModified(request, etag)) return *not_modified;
  PlanBytesSlot slot(static_cast<std::int64_t>(job->result_json.size()));
  if (!slot.held()) {
    HttpResponse res = Problem(503, "busy", "other pictures of large plans are being drawn");
    res.SetHeader("Retry-After", "1");
    return res;
  }
  // The stored plan was written by this service: failing to read it back is its fault (500).
  const nlohmann::json plan = nlohmann::json::parse(job->result_json, nullptr, false);
  if (plan.is_discarded()) return Problem(500, "internal", "stored plan is not JSON");
  render::PlanScene scene = render::ReadPlanScene(plan, *bin);
  if (scene.no_such_bin) {
    return Problem(404, "not-found",
                   "job '" + Echo(id) + "' has " + std::to_string(scene.bins) +
                       (scene.bins == 1 ? " bin" : " bins") + ", no bin " + std::to_string(*bin));
  }
  if (!scene.scene) {
    return Problem(500, "internal", "stored plan unreadable: " + scene.errors.Summary());
  }
  const auto placements = static_cast<std::int64_t>(scene.scene->boxes.size());
  if (query.options.step > placements) {
    return Problem(400, "bad-request", "invalid query parameters",
                   {{"/query/step", "must be from 0 to " + std::to_string(placements) + " (bin " +
                                        std::to_string(*bin) + "'s placements)"}});
  }
  const std::int64_t drawn = query.options.step < 0 ? placements : query.options.step;
  if (drawn > render::kMaxPictureBoxes) {
    return Problem(422, "too-large",
                   "bin " + std::to_string(*bin) + " has " + std::to_string(placements) +
                       " placements; a picture draws at most " +
                       std::to_string(render::kMaxPictureBoxes),
                   {{"/query/step", "give at most " + std::to_string(render::kMaxPictureBoxes)}});
  }
  Result<std::string> picture = render::RenderPicture(
      *scene.scene, query.options, png ? render::Format::kPng : render::Format::kSvg);
  if (!picture.ok()) return Problem(500, "internal", picture.status().message());
  HttpResponse res;
  res.status = 200;
  res.content_type = png ? "image/png" : "image/svg+xml";
  res.body = std::move(*picture);
  res.SetHeader("ETag", etag);
  return res;
}

}  // namespace jp::service
