// GET /v1/jobs/{id}/bins/{k}.png and .svg: an isometric picture of bin k of a succeeded pack
// job's plan (service/render/), ?step=N for its first N placements in sequence order,
// ?width=PX (64..4096, default 800). 400 for a bad k, step or width, 404 for an unknown job or
// bin, 409 for a job without a plan (as packlist.xml).
#pragma once

#include "service/http/handlers_context.h"

namespace jp::service {

HttpResponse HandleGetBinPicture(const HandlerContext& ctx, const HttpRequest& request,
                                 const RouteMatch& match);

}  // namespace jp::service
