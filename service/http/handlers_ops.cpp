#include "service/http/handlers_ops.h"

#include <nlohmann/json.hpp>

#include "service/http/openapi_embed.h"
#include "service/http/problem.h"
#include "service/worker/worker_monitor.h"

namespace jp::service {

HttpResponse HandleHealthz() { return JsonResponse(200, R"({"status":"ok"})"); }

HttpResponse HandleReadyz(const HandlerContext& ctx) {
  Result<JobCounts> counts = ctx.store->Counts();
  if (!counts.ok()) {
    return Problem(503, "not-ready", "the job store cannot be read: " + counts.status().message());
  }
  int alive = ctx.workers ? ctx.workers->alive() : 0;
  if (alive <= 0) return Problem(503, "not-ready", "no worker is alive");
  return JsonResponse(200, nlohmann::json{{"status", "ready"}, {"workers", alive}}.dump());
}

HttpResponse HandleMetrics(const HandlerContext& ctx) {
  MetricsGauges gauges;
  Result<JobCounts> counts = ctx.store->Counts();
  if (counts.ok()) gauges.jobs = *counts;
  if (ctx.workers) {
    gauges.workers_busy = ctx.workers->busy();
    gauges.workers_total = ctx.workers->alive();
  }
  HttpResponse res;
  res.content_type = "text/plain; version=0.0.4; charset=utf-8";
  res.body = ctx.metrics->Render(gauges);
  return res;
}

HttpResponse HandleOpenApi() {
  std::string_view yaml = OpenApiYaml();
  if (yaml.empty()) return Problem(404, "not-found", "no openapi.yaml was embedded at build time");
  HttpResponse res;
  res.content_type = "application/yaml";
  res.body = std::string(yaml);
  return res;
}

}  // namespace jp::service
