// GET /v1/jobs/{id}/events: a text/event-stream of the job's event log, resumable by seq; the
// event-log streamer it and the execution trajectory share.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "service/http/handlers_context.h"

namespace jp::service {

void HandleJobEvents(const HandlerContext& ctx, const HttpRequest& request, const std::string& id,
                     Reply reply);

// One job's event log streamed after a seq: a page of events read from the store, formatted and
// written, and the next page read only once the socket took it, so a reader's memory stays
// bounded by one page (and one write by max_write_bytes) whatever the log's length or the
// reader's speed. When the log has nothing new it looks again every sse_poll_ms and writes
// `keepalive` when nothing was written for sse_heartbeat_ms; it ends once the job is finished
// and the log has nothing more. Serves GET /v1/jobs/{id}/events and the execution trajectory.
struct EventLogStream {
  std::string job_id;
  std::int64_t after_seq = 0;  // the last seq the reader has
  int page = 64;
  std::size_t max_write_bytes = 256 * 1024;  // a page is cut after the event that passes this
  std::string keepalive;
  // Before each read: false ends the stream (the job is gone). May note the job's state.
  std::function<bool()> before_read = [] { return true; };
  std::function<std::string(const JobEvent&)> format;
  // After a page: the job is finished (then the stream ends once the log has no more).
  std::function<bool()> finished;
};
// Starts the stream on `sink` (on the context's pool).
void StreamEventLog(const HandlerContext& ctx, EventLogStream stream,
                    std::shared_ptr<EventSink> sink);

// "id: <seq>\nevent: <type>\ndata: ...\n\n". A "status" event's payload is applied to `job`
// (which then holds the state as of that event) and the data is the job without result; other
// types carry their payload as data.
std::string FormatEvent(Job& job, const JobEvent& event);
// Copies a "status" payload's fields (see StatusEventPayload) into `job`; ignores a bad one.
void ApplyStatusPayload(const std::string& payload, Job* job);
inline constexpr std::string_view kSseKeepalive = ": keepalive\n\n";
// Last-Event-ID as a seq; nullopt when absent or not a non-negative integer.
std::optional<std::int64_t> ParseLastEventId(std::string_view value);

}  // namespace jp::service
