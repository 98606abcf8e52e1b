// GET /v1/jobs/{id}/events: a text/event-stream of the job's event log, resumable by seq.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "service/http/handlers_context.h"

namespace jp::service {

void HandleJobEvents(const HandlerContext& ctx, const HttpRequest& request, const std::string& id,
                     Reply reply);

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
