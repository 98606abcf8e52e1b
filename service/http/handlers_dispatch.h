// Runs the handler of a matched route.
#pragma once

#include "service/http/handlers_context.h"

namespace jp::service {

// Call on the store pool. `match.id` must not be kNone. The auth hook (auth.h) runs first and
// records the caller on `request`.
void HandleRoute(const HandlerContext& ctx, HttpRequest& request, const RouteMatch& match,
                 Reply reply);

}  // namespace jp::service
