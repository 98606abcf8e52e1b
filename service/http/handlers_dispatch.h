// Runs the handler of a matched route.
#pragma once

#include "service/http/handlers_context.h"

namespace jp::service {

// Call on the store pool. `match.id` must not be kNone.
void HandleRoute(const HandlerContext& ctx, const HttpRequest& request, const RouteMatch& match,
                 Reply reply);

}  // namespace jp::service
