#include "service/http/sse_events.h"

#include <chrono>
#include <memory>

#include <nlohmann/json.hpp>

#include "service/common/decimal.h"
#include "service/http/http_job_json.h"
#include "service/http/problem.h"

namespace jp::service {
namespace {

using Clock = std::chrono::steady_clock;

// Polls the job every sse_poll_ms and writes an event for each new version, a keepalive comment
// when nothing was written for sse_heartbeat_ms; ends after the event of a finished job.
struct EventLoop : std::enable_shared_from_this<EventLoop> {
  const HandlerContext* ctx;
  std::string id;
  std::int64_t last_version = -1;
  std::shared_ptr<EventSink> sink;
  Clock::time_point last_write = Clock::now();

  void Poll() {
    if (ctx->Stopping()) return sink->End();
    Result<Job> job = ctx->store->Get(id);
    if (!job.ok()) return sink->End();  // deleted meanwhile, or the store failed
    std::string out;
    if (job->version > last_version) {
      out = FormatStatusEvent(*job);
      last_version = job->version;
    } else if (Clock::now() - last_write >=
               std::chrono::milliseconds(ctx->config->sse_heartbeat_ms)) {
      out = std::string(kSseKeepalive);
    }
    bool done = IsFinished(job->status) && last_version >= job->version;
    if (out.empty()) {
      if (done) return sink->End();
      return ScheduleNext();
    }
    last_write = Clock::now();
    sink->Write(std::move(out), [self = shared_from_this(), done](bool ok) {
      if (!ok) return;  // client gone
      if (done) return self->sink->End();
      self->ScheduleNext();
    });
  }

  void ScheduleNext() {
    ctx->pool->After(std::chrono::milliseconds(ctx->config->sse_poll_ms),
                     [self = shared_from_this()] { self->Poll(); });
  }
};

}  // namespace

std::string FormatStatusEvent(const Job& job) {
  return "id: " + std::to_string(job.version) + "\nevent: status\ndata: " +
         JobObject(job).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n\n";
}

std::optional<std::int64_t> ParseLastEventId(std::string_view value) {
  if (value.size() > 18) return std::nullopt;
  return ParseDecimal(value, 0, INT64_MAX);
}

void HandleJobEvents(const HandlerContext& ctx, const HttpRequest& request, const std::string& id,
                     Reply reply) {
  Result<Job> job = ctx.store->Get(id);
  if (!job.ok()) {
    if (job.status().code() == StatusCode::kNotFound) {
      return reply(Problem(404, "not-found", "no job with id '" + Echo(id) + "'"));
    }
    return reply(StoreErrorProblem(job.status()));
  }
  auto loop = std::make_shared<EventLoop>();
  loop->ctx = &ctx;
  loop->id = id;
  loop->last_version = ParseLastEventId(request.Header("Last-Event-ID")).value_or(-1);

  HttpResponse res;
  res.status = 200;
  res.content_type = "text/event-stream";
  res.SetHeader("Cache-Control", "no-cache");
  res.stream = [loop](std::shared_ptr<EventSink> sink) {
    loop->sink = std::move(sink);
    loop->ctx->pool->Post([loop] { loop->Poll(); });
  };
  reply(std::move(res));
}

}  // namespace jp::service
