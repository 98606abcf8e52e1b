// POST /v1/orders: validate, store durably, wake a worker; optionally hold the response until
// the job finishes (Prefer: wait=N).
#pragma once

#include <optional>
#include <string_view>

#include "service/http/handlers_context.h"

namespace jp::service {

void HandleCreateOrder(const HandlerContext& ctx, const HttpRequest& request, Reply reply);

// Header parsing, exposed for tests.
bool IsJsonMediaType(std::string_view content_type);  // application/json[; params]
bool IsXmlMediaType(std::string_view content_type);   // application/xml or text/xml[; params]
bool IsValidIdempotencyKey(std::string_view key);     // 1..255 printable ASCII
std::optional<int> PreferWaitSeconds(std::string_view prefer);  // capped at 60

}  // namespace jp::service
