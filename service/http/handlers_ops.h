// Operational endpoints: /healthz, /readyz, /metrics, /openapi.yaml.
#pragma once

#include "service/http/handlers_context.h"

namespace jp::service {

HttpResponse HandleHealthz();
HttpResponse HandleReadyz(const HandlerContext& ctx);
HttpResponse HandleMetrics(const HandlerContext& ctx);
HttpResponse HandleOpenApi();

}  // namespace jp::service
