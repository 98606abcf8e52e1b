#include "service/http/handlers_cells.h"

#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "api/cell_json.h"
#include "api/execute_plan.h"
#include "api/json_fields.h"
#include "api/json_text.h"
#include "service/common/decimal.h"
#include "service/common/log.h"
#include "service/http/handlers_orders.h"
#include "service/http/problem.h"

namespace jp::service {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

ordered_json Rounded(double v, double step) {
  return ordered_json(api::JsonNumber(std::round(v * (1 / step)) / (1 / step)));
}

}  // namespace

ordered_json CellObject(const CellRecord& r) {
  const CellOffset& o = r.offset;
  ordered_json cell = ordered_json::parse(r.cell_json, nullptr, false);
  return {{"id", r.id},
          {"created_at", FormatTimestampMs(r.created_at_ms)},
          {"cell", std::move(cell)},
          {"offset",
           {{"x", Rounded(o.x, 1e-6)},
            {"y", Rounded(o.y, 1e-6)},
            {"z", Rounded(o.z, 1e-6)},
            {"yaw_deg", Rounded(o.yaw * 180 / std::numbers::pi, 1e-6)},
            {"updated_at", o.updated_at_ms > 0 ? ordered_json(FormatTimestampMs(o.updated_at_ms))
                                               : ordered_json(nullptr)},
            {"executions", o.executions}}}};
}

HttpResponse HandleCreateCell(const HandlerContext& ctx, const HttpRequest& request) {
  if (!IsJsonMediaType(request.Header("Content-Type"))) {
    return Problem(415, "unsupported-media-type", "Content-Type must be application/json");
  }
  if (request.body.size() > kMaxCellBodyBytes) {
    return Problem(413, "body-too-large",
                   "a cell document is at most " + std::to_string(kMaxCellBodyBytes) + " bytes");
  }
  api::ValidationErrors errors;
  std::optional<json> doc = api::ParseJsonText(request.body, 8, &errors);
  if (!doc) {
    if (errors.syntax) return Problem(400, "malformed-json", errors.Summary());
    return Problem(422, "validation", "the cell is invalid", errors.errors);
  }
  std::optional<exec::Cell> cell = api::ParseCell(*doc, &errors);
  if (!cell) return Problem(422, "validation", "the cell is invalid", errors.errors);
  Result<CellRecord> created =
      ctx.cells->Create(api::CellToJson(*cell).dump(), ctx.env->NowMs(), request.caller.owner);
  if (!created.ok()) return StoreErrorProblem(created.status());
  HttpResponse res = JsonResponse(201, CellObject(*created).dump());
  res.SetHeader("Location", "/v1/cells/" + created->id);
  return res;
}

HttpResponse HandleGetCell(const HandlerContext& ctx, const std::string& id) {
  Result<CellRecord> cell = ctx.cells->Get(id);
  if (!cell.ok()) {
    if (cell.status().code() == StatusCode::kNotFound) return NoCellProblem(id);
    return StoreErrorProblem(cell.status());
  }
  return JsonResponse(200, CellObject(*cell).dump());
}

HttpResponse HandleListCells(const HandlerContext& ctx, const HttpRequest& request) {
  std::vector<std::pair<std::string, std::string>> params;
  if (!ParseQuery(request.query, &params)) {
    return Problem(400, "bad-request", "malformed query string", {{"/query", "bad % escape"}});
  }
  int limit = 20;
  std::string token;
  std::vector<api::FieldError> errors;
  std::set<std::string> seen;
  for (const auto& [key, value] : params) {
    const std::string pointer = "/query/" + key;
    if (key != "limit" && key != "page_token") continue;  // unknown parameters are ignored
    if (!seen.insert(key).second) {
      errors.push_back({pointer, "given more than once"});
      continue;
    }
    if (key == "limit") {
      std::optional<std::int64_t> v = ParseDecimal(value, 1, kMaxCellPage);
      if (v) limit = static_cast<int>(*v);
      else errors.push_back({pointer, "must be an integer from 1 to 100"});
    } else if (value.empty()) {
      errors.push_back({pointer, "must not be empty"});
    } else {
      token = value;
    }
  }
  if (!errors.empty()) return Problem(400, "bad-request", "invalid query parameters", errors);
  Result<CellPage> page = ctx.cells->List(limit, token, request.caller.ListFilter());
  if (!page.ok()) {
    if (page.status().code() == StatusCode::kInvalidArgument) {
      return Problem(400, "bad-request", "invalid page_token",
                     {{"/query/page_token", "not a token from a previous page"}});
    }
    return StoreErrorProblem(page.status());
  }
  ordered_json cells = ordered_json::array();
  for (const CellRecord& r : page->cells) cells.push_back(CellObject(r));
  ordered_json doc = {{"cells", std::move(cells)}, {"next_page_token", nullptr}};
  if (!page->next_page_token.empty()) doc["next_page_token"] = page->next_page_token;
  return JsonResponse(200, doc.dump());
}

namespace {

constexpr int kJobsPerPage = 100;  // the unfinished jobs walk's page

// The id of an unfinished execution (queued or running) of cell `id`, if any. Walks the
// unfinished jobs (bounded by the queue and the workers) and reads each execution's request.
Result<std::optional<std::string>> ExecutionUsing(const HandlerContext& ctx,
                                                  const std::string& id) {
  for (JobStatus status : {JobStatus::kRunning, JobStatus::kQueued}) {
    std::string token;
    do {
      Result<JobPage> page = ctx.store->List(status, kJobsPerPage, token);
      if (!page.ok()) return page.status();
      for (const Job& listed : page->jobs) {
        if (listed.kind != JobKind::kExecute) continue;
        Result<Job> job = ctx.store->Get(listed.id);
        if (!job.ok()) {
          if (job.status().code() == StatusCode::kNotFound) continue;  // deleted meanwhile
          return job.status();
        }
        api::ValidationErrors errors;
        std::optional<api::ExecutionRequest> request =
            api::ParseExecutionRequest(job->order_json, &errors);
        if (request && request->cell_id == id) return std::optional<std::string>(job->id);
      }
      token = page->next_page_token;
    } while (!token.empty());
  }
  return std::optional<std::string>();
}

}  // namespace

HttpResponse HandleDeleteCell(const HandlerContext& ctx, const std::string& id) {
  Result<CellRecord> cell = ctx.cells->Get(id);
  if (!cell.ok()) {
    if (cell.status().code() == StatusCode::kNotFound) return NoCellProblem(id);
    return StoreErrorProblem(cell.status());
  }
  Result<std::optional<std::string>> user = ExecutionUsing(ctx, id);
  if (!user.ok()) return StoreErrorProblem(user.status());
  if (user->has_value()) {
    return Problem(409, "cell-in-use",
                   "cell '" + Echo(id) + "' is used by execution '" + **user +
                       "', which has not finished; cancel it or wait for it to end");
  }
  Status deleted = ctx.cells->Delete(id);
  if (!deleted.ok()) {
    if (deleted.code() == StatusCode::kNotFound) return NoCellProblem(id);
    return StoreErrorProblem(deleted);
  }
  HttpResponse res;
  res.status = 204;
  return res;
}

}  // namespace jp::service
