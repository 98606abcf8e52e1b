#include "service/http/handlers_orders.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include <boost/algorithm/string/classification.hpp>
#include <boost/algorithm/string/trim.hpp>
#include <boost/beast/core/string.hpp>

#include <nlohmann/json.hpp>

#include "api/callback_url.h"
#include "api/order_json.h"
#include "api/vmac_xml.h"
#include "service/common/decimal.h"
#include "service/common/ip_classify.h"
#include "service/common/log.h"
#include "service/http/http_job_json.h"
#include "service/http/problem.h"
#include "service/http/sha256.h"
#include "service/worker/worker_monitor.h"

namespace jp::service {
namespace {

constexpr int kMaxWaitSeconds = 60;

// Optional whitespace (RFC 9110 OWS) around a header element.
std::string_view Trim(std::string_view s) {
  return boost::algorithm::trim_copy_if(s, boost::algorithm::is_any_of(" \t"));
}

struct Created {
  Job job;
  bool replayed = false;
  std::optional<int> wait_seconds;
};

HttpResponse CreatedResponse(const Created& c) {
  bool finished = IsFinished(c.job.status);
  HttpResponse res = JsonResponse(finished ? 200 : 202, JobJsonText(c.job, finished));
  res.SetHeader("Location", "/v1/jobs/" + c.job.id);
  res.SetHeader("ETag", JobEtag(c.job));
  if (!finished) res.SetHeader("Retry-After", "1");
  if (c.replayed) res.SetHeader("Idempotency-Replayed", "true");
  if (finished && c.wait_seconds) {
    res.SetHeader("Preference-Applied", "wait=" + std::to_string(*c.wait_seconds));
  }
  return res;
}

// Re-reads the job on a timer until it finishes, the wait is over or the server stops.
struct WaitLoop : std::enable_shared_from_this<WaitLoop> {
  const HandlerContext* ctx;
  Created created;
  std::chrono::steady_clock::time_point deadline;
  Reply reply;

  void Poll() {
    Result<Job> job = ctx->store->Get(created.job.id);
    if (job.ok()) created.job = std::move(*job);
    // A failed read (e.g. the job was deleted meanwhile) answers with what was last seen.
    if (!job.ok() || IsFinished(created.job.status) || ctx->Stopping() ||
        std::chrono::steady_clock::now() >= deadline) {
      return reply(CreatedResponse(created));
    }
    ctx->pool->After(std::chrono::milliseconds(ctx->config->wait_poll_ms),
                     [self = shared_from_this()] { self->Poll(); });
  }
};

// Whether callbacks may reach `callback_url` (syntax checked by ParseOrder): its host must be or
// resolve to public addresses only, unless serve --allow-private-callbacks. The deliverer
// checks again before every attempt.
Status CheckCallbackTarget(const std::string& callback_url, bool allow_private) {
  std::string why;
  std::optional<api::CallbackUrl> url = api::ParseCallbackUrl(callback_url, &why);
  if (!url) return Status::InvalidArgument(why);
  Result<std::vector<std::string>> addresses = ResolveCallbackHost(url->host, allow_private);
  return addresses.ok() ? Status::Ok() : addresses.status();
}

}  // namespace

bool IsJsonMediaType(std::string_view content_type) {
  std::string_view type = Trim(content_type.substr(0, content_type.find(';')));
  return boost::beast::iequals(type, "application/json");
}

bool IsXmlMediaType(std::string_view content_type) {
  std::string_view type = Trim(content_type.substr(0, content_type.find(';')));
  return boost::beast::iequals(type, "application/xml") || boost::beast::iequals(type, "text/xml");
}

bool IsValidIdempotencyKey(std::string_view key) {
  if (key.empty() || key.size() > 255) return false;
  return std::all_of(key.begin(), key.end(), [](char c) { return c >= 0x20 && c <= 0x7e; });
}

std::optional<int> PreferWaitSeconds(std::string_view prefer) {
  // Preferences are comma-separated; each may carry ";"-parameters we do not use.
  while (!prefer.empty()) {
    std::size_t comma = prefer.find(',');
    std::string_view pref = prefer.substr(0, comma);
    prefer = comma == std::string_view::npos ? std::string_view{} : prefer.substr(comma + 1);
    pref = Trim(pref.substr(0, pref.find(';')));
    std::size_t eq = pref.find('=');
    if (eq == std::string_view::npos || !boost::beast::iequals(Trim(pref.substr(0, eq)), "wait"))
      continue;
    std::string_view value = Trim(pref.substr(eq + 1));
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') {
      value = value.substr(1, value.size() - 2);
    }
    // Any number past the cap means the cap, however many digits it has.
    std::optional<std::int64_t> seconds = ParseDecimalCapped(value, kMaxWaitSeconds);
    if (!seconds) return std::nullopt;
    return static_cast<int>(*seconds);
  }
  return std::nullopt;
}

void HandleCreateOrder(const HandlerContext& ctx, const HttpRequest& request, Reply reply) {
  const bool xml = IsXmlMediaType(request.Header("Content-Type"));
  if (!xml && !IsJsonMediaType(request.Header("Content-Type"))) {
    return reply(Problem(415, "unsupported-media-type",
                         "Content-Type must be application/json (or application/xml: a VMAC "
                         "order.xml)"));
  }
  std::string key;
  if (request.HasHeader("Idempotency-Key")) {
    key = std::string(request.Header("Idempotency-Key"));
    if (!IsValidIdempotencyKey(key)) {
      return reply(Problem(400, "bad-request",
                           "Idempotency-Key must be 1 to 255 printable ASCII characters",
                           {{"/headers/Idempotency-Key", "1 to 255 printable ASCII characters"}}));
    }
  }

  api::ValidationErrors errors;
  api::OrderLimits limits;
  limits.max_units = ctx.config->max_units;
  // The body's own bound (413) is the one for XML too.
  limits.max_xml_bytes = static_cast<std::size_t>(ctx.config->max_body_bytes);
  // A VMAC order.xml becomes the JSON order document here, at the edge: that is what is stored,
  // validated and planned, so both forms share one path (and one idempotency digest).
  std::string order_json;
  if (xml) {
    std::optional<nlohmann::json> doc = api::VmacOrderToJson(request.body, &errors, limits);
    if (!doc) {
      if (errors.syntax) return reply(Problem(400, "malformed-xml", errors.Summary()));
      return reply(Problem(422, "validation", "the order is invalid", errors.errors));
    }
    order_json = doc->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  const std::string& order_text = xml ? order_json : request.body;
  std::optional<api::Order> order = api::ParseOrder(order_text, &errors, limits);
  if (!order) {
    if (errors.syntax) return reply(Problem(400, "malformed-json", errors.Summary()));
    return reply(Problem(422, "validation", "the order is invalid", errors.errors));
  }
  if (!order->callback_url.empty()) {
    Status target = CheckCallbackTarget(order->callback_url, ctx.config->allow_private_callbacks);
    if (!target.ok()) {
      return reply(Problem(422, "validation", "the order is invalid",
                           {{"/callback_url", target.message()}}));
    }
  }

  NewJob job;
  job.order_json = order_text;
  job.order_id = order->order_id;
  job.planner = api::PlannerName(order->planner);
  job.idempotency_key = std::move(key);
  job.body_sha256 = Sha256Hex(order_text);
  job.total = order->instance.total_units();
  job.now_ms = ctx.env->NowMs();
  job.owner = request.caller.owner;
  job.callback_url = order->callback_url;
  Result<CreateResult> created = ctx.store->Create(job, ctx.config->max_queue);
  if (!created.ok()) return reply(CreateJobProblem(created.status()));
  if (created->created && ctx.workers) ctx.workers->Wake();

  auto loop = std::make_shared<WaitLoop>();
  loop->ctx = &ctx;
  loop->created = {std::move(created->job), !created->created,
                   PreferWaitSeconds(request.Header("Prefer"))};
  int wait = loop->created.wait_seconds.value_or(0);
  if (wait <= 0 || IsFinished(loop->created.job.status)) {
    return reply(CreatedResponse(loop->created));
  }
  loop->deadline = std::chrono::steady_clock::now() + std::chrono::seconds(wait);
  loop->reply = std::move(reply);
  ctx.pool->After(std::chrono::milliseconds(ctx.config->wait_poll_ms), [loop] { loop->Poll(); });
}

}  // namespace jp::service
