// GET/DELETE /v1/jobs/{id}, POST /v1/jobs/{id}/cancel, GET /v1/jobs.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "service/http/handlers_context.h"

namespace jp::service {

HttpResponse HandleGetJob(const HandlerContext& ctx, const HttpRequest& request,
                          const std::string& id);
// GET /v1/jobs/{id} answered from ctx.job_cache (a finished job's document), without the store;
// nullopt on a miss. HandleGetJob tries it first (the session runs it on the I/O thread when
// the cache holds the job).
std::optional<HttpResponse> CachedGetJob(const HandlerContext& ctx, std::string_view id,
                                         std::optional<std::string_view> if_none_match);
HttpResponse HandleListJobs(const HandlerContext& ctx, const HttpRequest& request);
HttpResponse HandleCancelJob(const HandlerContext& ctx, const std::string& id);
HttpResponse HandleDeleteJob(const HandlerContext& ctx, const std::string& id);
// GET /v1/jobs/{id}/packlist.xml: a succeeded pack job's plan as a VMAC pack list.
HttpResponse HandleGetPackList(const HandlerContext& ctx, const std::string& id);

// True when an If-None-Match value ("*", or a list of possibly weak tags) matches `etag`.
bool IfNoneMatchHits(std::string_view if_none_match, std::string_view etag);
// A 304 carrying `etag` when the request's If-None-Match matches it; nullopt otherwise.
std::optional<HttpResponse> NotModified(const HttpRequest& request, const std::string& etag);

// The job `id` when it is a succeeded pack job (one with a plan). Otherwise *problem is the
// answer: 404 for an unknown job, the store's error, or 409 `no-plan` saying that only such a
// job has `what` (e.g. "a pack list", "pictures").
Result<Job> GetPlannedJob(const HandlerContext& ctx, const std::string& id, std::string_view what,
                          HttpResponse* problem);

}  // namespace jp::service
