#include "service/http/sse_events.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include <nlohmann/json.hpp>

#include "service/common/decimal.h"
#include "service/http/http_job_json.h"
#include "service/http/problem.h"

namespace jp::service {
namespace {

using Clock = std::chrono::steady_clock;

struct EventLogLoop : std::enable_shared_from_this<EventLogLoop> {
  const HandlerContext* ctx = nullptr;
  EventLogStream stream;
  std::shared_ptr<EventSink> sink;
  Clock::time_point last_write = Clock::now();

  void Poll() {
    if (ctx->Stopping()) return sink->End();
    if (!stream.before_read()) return sink->End();
    Result<std::vector<JobEvent>> events =
        ctx->store->ReadEvents(stream.job_id, stream.after_seq, stream.page);
    if (!events.ok()) return sink->End();  // deleted meanwhile, or the store failed
    std::string out;
    bool cut = false;
    for (const JobEvent& e : *events) {
      out += stream.format(e);
      stream.after_seq = e.seq;
      if (out.size() >= stream.max_write_bytes) {
        cut = true;
        break;
      }
    }
    const bool more = cut || static_cast<int>(events->size()) == stream.page;
    const bool done = stream.finished() && !more;
    if (out.empty()) {
      if (done) return sink->End();
      if (Clock::now() - last_write < std::chrono::milliseconds(ctx->config->sse_heartbeat_ms)) {
        return ScheduleNext();
      }
      out = stream.keepalive;
    }
    last_write = Clock::now();
    sink->Write(std::move(out), [self = shared_from_this(), done, more](bool ok) {
      if (!ok) return;  // client gone
      if (done) return self->sink->End();
      if (more) return self->ctx->pool->Post([self] { self->Poll(); });
      self->ScheduleNext();
    });
  }

  void ScheduleNext() {
    ctx->pool->After(std::chrono::milliseconds(ctx->config->sse_poll_ms),
                     [self = shared_from_this()] { self->Poll(); });
  }
};

}  // namespace

void StreamEventLog(const HandlerContext& ctx, EventLogStream stream,
                    std::shared_ptr<EventSink> sink) {
  auto loop = std::make_shared<EventLogLoop>();
  loop->ctx = &ctx;
  loop->stream = std::move(stream);
  loop->sink = std::move(sink);
  ctx.pool->Post([loop] { loop->Poll(); });
}

void ApplyStatusPayload(const std::string& payload, Job* job) {
  nlohmann::json p = nlohmann::json::parse(payload, nullptr, false);
  if (!p.is_object()) return;
  auto int_of = [&](const char* key, std::int64_t fallback) {
    auto it = p.find(key);
    return it != p.end() && it->is_number_integer() ? it->get<std::int64_t>() : fallback;
  };
  if (auto it = p.find("status"); it != p.end() && it->is_string()) {
    job->status = ParseJobStatus(it->get<std::string>()).value_or(job->status);
  }
  job->placed = int_of("placed", job->placed);
  job->total = int_of("total", job->total);
  job->attempts = static_cast<int>(int_of("attempts", job->attempts));
  job->started_at_ms = int_of("started_at_ms", job->started_at_ms);
  job->finished_at_ms = int_of("finished_at_ms", job->finished_at_ms);
  job->version = int_of("version", job->version);
  if (auto it = p.find("error"); it != p.end() && it->is_string()) job->error = *it;
  if (auto it = p.find("cancel_requested"); it != p.end() && it->is_boolean()) {
    job->cancel_requested = it->get<bool>();
  }
}

std::string FormatEvent(Job& job, const JobEvent& event) {
  std::string data;
  if (event.type == "status") {
    ApplyStatusPayload(event.payload, &job);
    data = JobObject(job).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } else {
    data = event.payload;  // one line of JSON, checked by the store
  }
  return "id: " + std::to_string(event.seq) + "\nevent: " + event.type + "\ndata: " + data + "\n\n";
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
      return reply(NoJobProblem(id));
    }
    return reply(StoreErrorProblem(job.status()));
  }
  // The job's immutable fields (id, kind, order_id, created_at) and the last state streamed:
  // status events are applied to it as they are formatted (one indexed range read per poll, no
  // job snapshot).
  auto streamed = std::make_shared<Job>();
  std::optional<std::int64_t> last_seen = ParseLastEventId(request.Header("Last-Event-ID"));
  EventLogStream stream;
  stream.job_id = id;
  // A fresh reader starts at the latest event (the job's current state), a resuming one right
  // after the last event it saw.
  // An id past the log (a client's invention) counts as "seen everything so far", so the
  // stream still follows what comes next and ends with the job.
  stream.after_seq = last_seen ? std::min(*last_seen, job->event_seq)
                               : std::max<std::int64_t>(job->event_seq - 1, 0);
  stream.keepalive = std::string(kSseKeepalive);
  stream.format = [streamed](const JobEvent& e) { return FormatEvent(*streamed, e); };
  if (!last_seen && IsFinished(job->status)) {
    // A finished job's log may end with callback attempts (at most kMaxCallbackAttempts): a
    // fresh reader starts at the event that finished it, and sees the attempts after it.
    const std::int64_t from = std::max<std::int64_t>(job->event_seq - kMaxCallbackAttempts - 1, 0);
    Result<std::vector<JobEvent>> tail = ctx.store->ReadEvents(id, from, kMaxCallbackAttempts + 1);
    if (tail.ok()) {
      for (const JobEvent& e : *tail) {
        if (e.type == "status") stream.after_seq = e.seq - 1;
      }
    }
  }
  // Only "finished" of the current state matters before the first event is applied: it ends
  // the stream once the log has nothing after after_seq (a finished job's last event is the
  // one that finished it).
  stream.finished = [streamed] { return IsFinished(streamed->status); };
  *streamed = std::move(*job);

  HttpResponse res;
  res.status = 200;
  res.content_type = "text/event-stream";
  res.SetHeader("Cache-Control", "no-cache");
  res.stream = [&ctx, stream = std::move(stream)](std::shared_ptr<EventSink> sink) {
    StreamEventLog(ctx, stream, std::move(sink));
  };
  reply(std::move(res));
}

}  // namespace jp::service
