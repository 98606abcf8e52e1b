// GET /v1/jobs/{id}/events: a text/event-stream of the job's versions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "service/http/handlers_context.h"

namespace jp::service {

void HandleJobEvents(const HandlerContext& ctx, const HttpRequest& request, const std::string& id,
                     Reply reply);

// "id: <version>\nevent: status\ndata: <job without result>\n\n".
std::string FormatStatusEvent(const Job& job);
inline constexpr std::string_view kSseKeepalive = ": keepalive\n\n";
// Last-Event-ID as a version; nullopt when absent or not a non-negative integer.
std::optional<std::int64_t> ParseLastEventId(std::string_view value);

}  // namespace jp::service
