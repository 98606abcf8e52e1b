#include "service/http/handlers_jobs.h"

#include <set>

#include <boost/algorithm/string/classification.hpp>
#include <boost/algorithm/string/trim.hpp>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "api/vmac_xml.h"
#include "service/common/decimal.h"
#include "service/common/log.h"
#include "service/http/http_job_json.h"
#include "service/http/problem.h"

namespace jp::service {
namespace {

// Optional whitespace (RFC 9110 OWS) around a list element.
std::string_view Trim(std::string_view s) {
  return boost::algorithm::trim_copy_if(s, boost::algorithm::is_any_of(" \t"));
}

// Strict decimal in [lo, hi].
bool ParseBoundedInt(const std::string& s, int lo, int hi, int* out) {
  std::optional<std::int64_t> v = ParseDecimal(s, lo, hi);
  if (v) *out = static_cast<int>(*v);
  return v.has_value();
}

}  // namespace

bool IfNoneMatchHits(std::string_view if_none_match, std::string_view etag) {
  while (!if_none_match.empty()) {
    std::size_t comma = if_none_match.find(',');
    std::string_view tag = Trim(if_none_match.substr(0, comma));
    if_none_match =
        comma == std::string_view::npos ? std::string_view{} : if_none_match.substr(comma + 1);
    if (tag == "*") return true;
    if (tag.substr(0, 2) == "W/") tag.remove_prefix(2);  // weak comparison, RFC 9110 13.1.2
    if (tag == etag) return true;
  }
  return false;
}

std::optional<HttpResponse> NotModified(const HttpRequest& request, const std::string& etag) {
  if (!request.HasHeader("If-None-Match") ||
      !IfNoneMatchHits(request.Header("If-None-Match"), etag)) {
    return std::nullopt;
  }
  HttpResponse res;
  res.status = 304;
  res.SetHeader("ETag", etag);
  return res;
}

Result<Job> GetPlannedJob(const HandlerContext& ctx, const std::string& id, std::string_view what,
                          HttpResponse* problem) {
  Result<Job> job = ctx.store->Get(id);
  if (!job.ok()) {
    *problem = job.status().code() == StatusCode::kNotFound ? NoJobProblem(id)
                                                            : StoreErrorProblem(job.status());
    return job;
  }
  if (job->kind != JobKind::kPack || job->status != JobStatus::kSucceeded) {
    *problem = Problem(409, "no-plan",
                       "job '" + Echo(id) + "' is " + JobKindName(job->kind) + ", " +
                           JobStatusName(job->status) + ": only a succeeded pack job has " +
                           std::string(what));
    return Status::FailedPrecondition("no plan");
  }
  return job;
}

namespace {

// GET /v1/jobs/{id}'s answer with a job's document: 200 or, when If-None-Match hits, 304.
HttpResponse JobDocumentResponse(const std::string& etag, const std::string& body, bool finished,
                                 std::optional<std::string_view> if_none_match) {
  HttpResponse res;
  if (if_none_match && IfNoneMatchHits(*if_none_match, etag)) {
    res.status = 304;
  } else {
    res = JsonResponse(200, body);
  }
  res.SetHeader("ETag", etag);
  if (!finished) res.SetHeader("Retry-After", "1");
  return res;
}

}  // namespace

std::optional<HttpResponse> CachedGetJob(const HandlerContext& ctx, std::string_view id,
                                         std::optional<std::string_view> if_none_match) {
  if (!ctx.job_cache) return std::nullopt;
  std::optional<JobDocumentCache::Document> doc = ctx.job_cache->Find(id);
  if (!doc) return std::nullopt;
  return JobDocumentResponse(doc->etag, *doc->body, true, if_none_match);
}

HttpResponse HandleGetJob(const HandlerContext& ctx, const HttpRequest& request,
                          const std::string& id) {
  std::optional<std::string_view> if_none_match;
  if (request.HasHeader("If-None-Match")) if_none_match = request.Header("If-None-Match");
  if (std::optional<HttpResponse> cached = CachedGetJob(ctx, id, if_none_match)) return *cached;
  Result<Job> job = ctx.store->Get(id);
  if (!job.ok()) {
    if (job.status().code() == StatusCode::kNotFound) return NoJobProblem(id);
    return StoreErrorProblem(job.status());
  }
  std::string etag = JobEtag(*job);
  std::string body = JobJsonText(*job, true);
  const bool finished = IsFinished(job->status);
  HttpResponse res = JobDocumentResponse(etag, body, finished, if_none_match);
  if (finished && ctx.job_cache) ctx.job_cache->Insert(*job, std::move(etag), std::move(body));
  return res;
}

HttpResponse HandleListJobs(const HandlerContext& ctx, const HttpRequest& request) {
  std::vector<std::pair<std::string, std::string>> params;
  if (!ParseQuery(request.query, &params)) {
    return Problem(400, "bad-request", "malformed query string", {{"/query", "bad % escape"}});
  }
  std::optional<JobStatus> status;
  int limit = 20;
  std::string page_token;
  std::vector<api::FieldError> errors;
  std::set<std::string> seen;
  for (const auto& [key, value] : params) {
    if (key != "status" && key != "limit" && key != "page_token") continue;  // unknown: ignored
    std::string pointer = "/query/" + key;
    // Each parameter is single-valued: "limit=1&limit=2" is ambiguous, not "the last one wins".
    if (!seen.insert(key).second) {
      errors.push_back({pointer, "must be given at most once"});
      continue;
    }
    // An empty value is most likely a client's unset variable; "page_token=" would otherwise
    // silently restart at the first page.
    if (value.empty()) {
      errors.push_back({pointer, "must not be empty; leave the parameter out instead"});
    } else if (key == "status") {
      status = ParseJobStatus(value);
      if (!status) {
        errors.push_back({pointer, "must be one of queued, running, succeeded, failed, canceled"});
      }
    } else if (key == "limit") {
      if (!ParseBoundedInt(value, 1, 100, &limit)) {
        errors.push_back({pointer, "must be an integer from 1 to 100"});
      }
    } else {
      page_token = value;
    }
  }
  if (!errors.empty()) return Problem(400, "bad-request", "invalid query parameters", errors);

  Result<JobPage> page = ctx.store->List(status, limit, page_token, request.caller.ListFilter());
  if (!page.ok()) {
    if (page.status().code() == StatusCode::kInvalidArgument) {
      return Problem(400, "bad-request", page.status().message(),
                     {{"/query/page_token", "not a token from a previous page"}});
    }
    return StoreErrorProblem(page.status());
  }
  nlohmann::json jobs = nlohmann::json::array();
  for (const Job& job : page->jobs) jobs.push_back(JobObject(job));
  nlohmann::json doc = {{"jobs", std::move(jobs)}, {"next_page_token", nullptr}};
  if (!page->next_page_token.empty()) doc["next_page_token"] = page->next_page_token;
  return JsonResponse(200, doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

HttpResponse HandleCancelJob(const HandlerContext& ctx, const std::string& id) {
  Result<Job> job = ctx.store->RequestCancel(id, ctx.env->NowMs());
  if (!job.ok()) {
    switch (job.status().code()) {
      case StatusCode::kNotFound: return NoJobProblem(id);
      case StatusCode::kFailedPrecondition:
        return Problem(409, "not-cancelable", "job '" + Echo(id) + "' has already finished");
      default: return StoreErrorProblem(job.status());
    }
  }
  HttpResponse res = JsonResponse(IsFinished(job->status) ? 200 : 202, JobJsonText(*job, false));
  res.SetHeader("ETag", JobEtag(*job));
  if (!IsFinished(job->status)) res.SetHeader("Retry-After", "1");
  return res;
}

HttpResponse HandleDeleteJob(const HandlerContext& ctx, const std::string& id) {
  Status s = ctx.store->Delete(id);
  if (ctx.job_cache) ctx.job_cache->Erase(id);  // gone, or never cached (unfinished)
  if (s.ok()) {
    HttpResponse res;
    res.status = 204;
    return res;
  }
  switch (s.code()) {
    case StatusCode::kNotFound: return NoJobProblem(id);
    case StatusCode::kFailedPrecondition:
      return Problem(409, "not-deletable",
                     "job '" + Echo(id) + "' has not finished; cancel it first");
    default: return StoreErrorProblem(s);
  }
}

HttpResponse HandleGetPackList(const HandlerContext& ctx, const std::string& id) {
  HttpResponse problem;
  Result<Job> job = GetPlannedJob(ctx, id, "a pack list", &problem);
  if (!job.ok()) return problem;
  // The stored order and plan were accepted and written by this service; a failure to read
  // them back is the service's fault (500), never the client's. The order was accepted under
  // the limits in force then: read it back under the widest ones.
  api::OrderLimits limits;
  limits.max_units = std::max<std::int64_t>(limits.max_units, ctx.config->max_units);
  api::ValidationErrors errors;
  std::optional<api::Order> order = api::ParseOrder(job->order_json, &errors, limits);
  if (!order) return Problem(500, "internal", "stored order unreadable: " + errors.Summary());
  const nlohmann::json plan = nlohmann::json::parse(job->result_json, nullptr, false);
  std::optional<Solution> solution = api::ParsePlan(*order, plan, &errors);
  if (!solution) return Problem(500, "internal", "stored plan unreadable: " + errors.Summary());
  HttpResponse res;
  res.status = 200;
  res.content_type = "application/xml";
  res.body = api::VmacPackList(*order, *solution);
  res.SetHeader("ETag", JobEtag(*job));
  return res;
}

}  // namespace jp::service
