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

// Events read from the store and written per page: memory stays bounded by one page whatever
// the log's length or the reader's speed (the next page is read only once the socket took this
// one).
constexpr int kEventPage = 64;

// Reads the job's event log after `after_seq`, a page at a time, writes each page and waits for
// the socket before reading the next; when the log has nothing new it looks again every
// sse_poll_ms (one indexed range read, not a job snapshot) and sends a keepalive comment when
// nothing was written for sse_heartbeat_ms. Ends after the event of a finished job.
struct EventLoop : std::enable_shared_from_this<EventLoop> {
  const HandlerContext* ctx;
  Job job;  // the immutable fields (id, kind, order_id, created_at) and the last state streamed
  std::int64_t after_seq = 0;
  std::shared_ptr<EventSink> sink;
  Clock::time_point last_write = Clock::now();

  void Poll() {
    if (ctx->Stopping()) return sink->End();
    Result<std::vector<JobEvent>> events = ctx->store->ReadEvents(job.id, after_seq, kEventPage);
    if (!events.ok()) return sink->End();  // deleted meanwhile, or the store failed
    std::string out;
    for (const JobEvent& e : *events) {
      out += FormatEvent(job, e);
      after_seq = e.seq;
    }
    const bool done = IsFinished(job.status) && static_cast<int>(events->size()) < kEventPage;
    if (out.empty()) {
      if (done) return sink->End();
      if (Clock::now() - last_write < std::chrono::milliseconds(ctx->config->sse_heartbeat_ms)) {
        return ScheduleNext();
      }
      out = std::string(kSseKeepalive);
    }
    last_write = Clock::now();
    const bool more = static_cast<int>(events->size()) == kEventPage;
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
      return reply(Problem(404, "not-found", "no job with id '" + Echo(id) + "'"));
    }
    return reply(StoreErrorProblem(job.status()));
  }
  auto loop = std::make_shared<EventLoop>();
  loop->ctx = &ctx;
  std::optional<std::int64_t> last_seen = ParseLastEventId(request.Header("Last-Event-ID"));
  // A fresh reader starts at the latest event (the job's current state), a resuming one right
  // after the last event it saw.
  // An id past the log (a client's invention) counts as "seen everything so far", so the
  // stream still follows what comes next and ends with the job.
  loop->after_seq = last_seen ? std::min(*last_seen, job->event_seq)
                              : std::max<std::int64_t>(job->event_seq - 1, 0);
  if (!last_seen && IsFinished(job->status)) {
    // A finished job's log may end with callback attempts (at most kMaxCallbackAttempts): a
    // fresh reader starts at the event that finished it, and sees the attempts after it.
    const std::int64_t from = std::max<std::int64_t>(job->event_seq - kMaxCallbackAttempts - 1, 0);
    Result<std::vector<JobEvent>> tail = ctx.store->ReadEvents(id, from, kMaxCallbackAttempts + 1);
    if (tail.ok()) {
      for (const JobEvent& e : *tail) {
        if (e.type == "status") loop->after_seq = e.seq - 1;
      }
    }
  }
  // Only "finished" of the current state matters before the first event is applied: it ends
  // the stream once the log has nothing after after_seq (a finished job's last event is the
  // one that finished it).
  loop->job = std::move(*job);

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
