// Tenants through HandleRoute and the real handlers, on the in-memory stores (no sockets): with
// keys, what one key creates (jobs, executions, sessions, cells) is owned by it, listed only for
// it and answered as unknown to another key, an admin key sees all, Idempotency-Keys are per
// key, /metrics is admin's; without keys nothing changed. Covers handlers_dispatch.cpp (with
// auth_test.cpp for the decisions themselves).
#include "service/http/handlers_dispatch.h"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "service/http/auth.h"
#include "service/http/handlers_sessions.h"
#include "service/http/rate_limiter.h"
#include "service/store/memory_cell_store.h"
#include "service/store/memory_job_store.h"
#include "service/store/memory_key_store.h"
#include "service/store/memory_session_store.h"

namespace jp::service {
namespace {

using nlohmann::json;

constexpr std::int64_t kT0 = 1'700'000'000'000;

const std::string kOrder = R"({"order_id": "PAL-1", "bin": {"size": [1200, 800, 1000]},
  "items": [{"sku": "CARTON", "size": [400, 300, 200], "quantity": 2}]})";

const std::string kSessionOrder = R"({"order_id": "CELL-1", "units": "cm",
  "bin": {"size": [10, 10, 10]}, "items": [{"sku": "A", "size": [4, 4, 4], "quantity": 2}]})";

json Body(const HttpResponse& res) { return json::parse(res.body); }

class TenantRoutesTest : public ::testing::Test {
 protected:
  TenantRoutesTest() {
    ctx_.store = &jobs_;
    ctx_.sessions = &sessions_;
    ctx_.cells = &cells_;
    ctx_.config = &config_;
    ctx_.metrics = &metrics_;
    ctx_.live_sessions = &live_;
    ctx_.env = &env_;
  }

  // Turns keys on and makes keys a and b (scope orders) and root (admin).
  void UseKeys() {
    ctx_.keys = &keys_;
    a_ = MakeKey("a", KeyScope::kOrders);
    b_ = MakeKey("b", KeyScope::kOrders);
    root_ = MakeKey("root", KeyScope::kAdmin);
  }
  std::string MakeKey(const std::string& name, KeyScope scope) {
    std::string key = *GenerateApiKey();
    EXPECT_TRUE(keys_.Create(name, scope, ApiKeyDigest(key), kT0).ok());
    return key;
  }
  std::string IdOf(const std::string& key) { return keys_.FindByHash(ApiKeyDigest(key))->id; }

  HttpResponse Call(const std::string& method, const std::string& target, const std::string& key,
                    const std::string& body = "", const HeaderList& extra = {}) {
    HttpRequest request;
    request.method = method;
    std::string_view path, query;
    SplitTarget(target, &path, &query);
    request.path = std::string(path);
    request.query = std::string(query);
    if (!key.empty()) request.headers.emplace_back("Authorization", "Bearer " + key);
    if (!body.empty()) request.headers.emplace_back("Content-Type", "application/json");
    for (const auto& h : extra) request.headers.push_back(h);
    request.body = body;
    RouteMatch match = Route(method, path);
    EXPECT_NE(match.id, RouteId::kNone) << target;
    HttpResponse out;
    out.status = 0;
    HandleRoute(ctx_, request, match, [&](HttpResponse r) { out = std::move(r); });
    EXPECT_NE(out.status, 0) << "answered synchronously: " << target;
    return out;
  }
  std::string CreateJob(const std::string& key, const HeaderList& extra = {}) {
    HttpResponse res = Call("POST", "/v1/orders", key, kOrder, extra);
    EXPECT_EQ(res.status, 202) << res.body;
    return Body(res)["id"];
  }
  std::vector<std::string> ListedJobs(const std::string& key) {
    HttpResponse res = Call("GET", "/v1/jobs?limit=100", key);
    EXPECT_EQ(res.status, 200) << res.body;
    std::vector<std::string> ids;
    const json page = Body(res);
    for (const json& j : page["jobs"]) ids.push_back(j["id"]);
    return ids;
  }

  FakeEnv env_{kT0};
  ServerConfig config_;
  Metrics metrics_;
  MemoryJobStore jobs_{env_};
  MemorySessionStore sessions_{env_};
  MemoryCellStore cells_{env_};
  MemoryKeyStore keys_{env_};
  LiveSessions live_;
  HandlerContext ctx_;
  std::string a_, b_, root_;
};

TEST_F(TenantRoutesTest, WithoutKeysEveryoneSeesEverythingAsBefore) {
  const std::string job = CreateJob("");
  EXPECT_EQ(jobs_.Get(job)->owner, "");
  EXPECT_EQ(Call("GET", "/v1/jobs/" + job, "").status, 200);
  EXPECT_EQ(Call("GET", "/v1/jobs/" + job, "jpk_ignored").status, 200) << "keys are not read";
  EXPECT_EQ(ListedJobs(""), std::vector<std::string>{job});
  EXPECT_EQ(Call("GET", "/metrics", "").status, 200);
}

TEST_F(TenantRoutesTest, AJobIsItsCreatorsAndAnAdminsOnly) {
  UseKeys();
  EXPECT_EQ(Call("POST", "/v1/orders", "", kOrder).status, 401);
  EXPECT_EQ(jobs_.Counts()->queued, 0) << "a refused request creates nothing";
  const std::string a_job = CreateJob(a_);
  const std::string b_job = CreateJob(b_);
  EXPECT_EQ(jobs_.Get(a_job)->owner, IdOf(a_));

  EXPECT_EQ(Call("GET", "/v1/jobs/" + a_job, a_).status, 200);
  HttpResponse hidden = Call("GET", "/v1/jobs/" + a_job, b_);
  EXPECT_EQ(hidden.status, 404);
  EXPECT_EQ(Body(hidden)["detail"], "no job with id '" + a_job + "'");
  for (const char* suffix : {"/events", "/packlist.xml"}) {
    EXPECT_EQ(Call("GET", "/v1/jobs/" + a_job + suffix, b_).status, 404) << suffix;
  }
  EXPECT_EQ(Call("POST", "/v1/jobs/" + a_job + "/cancel", b_).status, 404);
  EXPECT_EQ(Call("DELETE", "/v1/jobs/" + a_job, b_).status, 404);
  EXPECT_EQ(Call("POST", "/v1/jobs/" + a_job + "/executions", b_, "{}").status, 404);
  EXPECT_FALSE(jobs_.Get(a_job)->cancel_requested);
  EXPECT_EQ(jobs_.Get(a_job)->status, JobStatus::kQueued) << "b changed nothing";

  EXPECT_EQ(ListedJobs(a_), std::vector<std::string>{a_job});
  EXPECT_EQ(ListedJobs(b_), std::vector<std::string>{b_job});
  EXPECT_EQ(ListedJobs(root_), (std::vector<std::string>{b_job, a_job}));
  EXPECT_EQ(Call("GET", "/v1/jobs/" + a_job, root_).status, 200);
  EXPECT_EQ(Call("POST", "/v1/jobs/" + a_job + "/cancel", root_).status, 200);
}

TEST_F(TenantRoutesTest, IdempotencyKeysArePerApiKey) {
  UseKeys();
  const HeaderList same = {{"Idempotency-Key", "po-1"}};
  const std::string a_job = CreateJob(a_, same);
  HttpResponse b_first = Call("POST", "/v1/orders", b_, kOrder, same);
  EXPECT_EQ(b_first.status, 202) << "b's key po-1 is not a's";
  EXPECT_NE(Body(b_first)["id"], a_job);
  HttpResponse a_again = Call("POST", "/v1/orders", a_, kOrder, same);
  EXPECT_EQ(Body(a_again)["id"], a_job);
}

TEST_F(TenantRoutesTest, SessionsAndCellsAreTheirCreatorsToo) {
  UseKeys();
  HttpResponse session = Call("POST", "/v1/sessions", a_, kSessionOrder);
  ASSERT_EQ(session.status, 201) << session.body;
  const std::string sid = Body(session)["id"];
  EXPECT_EQ(Call("GET", "/v1/sessions/" + sid, a_).status, 200);
  EXPECT_EQ(Call("GET", "/v1/sessions/" + sid, b_).status, 404);
  EXPECT_EQ(Call("POST", "/v1/sessions/" + sid + "/bins/close", b_, "{}").status, 404);
  EXPECT_EQ(Call("DELETE", "/v1/sessions/" + sid, b_).status, 404);
  EXPECT_EQ(Call("GET", "/v1/sessions/" + sid, root_).status, 200);

  HttpResponse cell = Call("POST", "/v1/cells", a_, R"({"reference": "kr120r2500pro"})");
  ASSERT_EQ(cell.status, 201) << cell.body;
  const std::string cid = Body(cell)["id"];
  EXPECT_EQ(Call("GET", "/v1/cells/" + cid, a_).status, 200);
  EXPECT_EQ(Call("GET", "/v1/cells/" + cid, b_).status, 404);
  EXPECT_EQ(Body(Call("GET", "/v1/cells", a_))["cells"].size(), 1u);
  EXPECT_TRUE(Body(Call("GET", "/v1/cells", b_))["cells"].empty());
  EXPECT_EQ(Body(Call("GET", "/v1/cells", root_))["cells"].size(), 1u);

  // b's execution may not name a's cell: answered as an unknown cell (422 on /cell).
  NewJob plan;
  plan.order_json = kOrder;
  plan.owner = IdOf(b_);
  plan.now_ms = kT0;
  const std::string plan_id = jobs_.Create(plan, 0)->job.id;
  ASSERT_TRUE(jobs_.ClaimNext("w", 1000, kT0)->has_value());
  ASSERT_TRUE(jobs_.Finish(plan_id, "w", JobStatus::kSucceeded, R"({"bins": []})", "", kT0).ok());
  HttpResponse foreign =
      Call("POST", "/v1/jobs/" + plan_id + "/executions", b_, json{{"cell", cid}}.dump());
  HttpResponse unknown = Call("POST", "/v1/jobs/" + plan_id + "/executions", b_,
                              json{{"cell", "c" + std::string(32, '0')}}.dump());
  EXPECT_EQ(foreign.status, 422) << foreign.body;
  EXPECT_EQ(unknown.status, 422) << unknown.body;
  EXPECT_EQ(Body(foreign)["errors"][0]["pointer"], "/cell");
  HttpResponse own = Call("POST", "/v1/jobs/" + plan_id + "/executions", b_,
                          json{{"cell", "kr120r2500pro"}}.dump());
  ASSERT_EQ(own.status, 202) << own.body;
  const std::string eid = Body(own)["id"];
  EXPECT_EQ(jobs_.Get(eid)->owner, IdOf(b_));
  EXPECT_EQ(Call("GET", "/v1/executions/" + eid, b_).status, 200);
  EXPECT_EQ(Call("GET", "/v1/executions/" + eid, a_).status, 404);
  EXPECT_EQ(Call("POST", "/v1/executions/" + eid + "/cancel", a_).status, 404);
  EXPECT_EQ(Call("GET", "/v1/executions/" + eid, root_).status, 200);
}

TEST_F(TenantRoutesTest, MetricsNeedsAdminHealthNeedsNothing) {
  UseKeys();
  EXPECT_EQ(Call("GET", "/metrics", "").status, 401);
  EXPECT_EQ(Call("GET", "/metrics", a_).status, 403);
  EXPECT_EQ(Call("GET", "/metrics", root_).status, 200);
  EXPECT_EQ(Call("GET", "/healthz", "").status, 200);
  EXPECT_EQ(Call("GET", "/openapi.yaml", "").status, 200);
}

TEST_F(TenantRoutesTest, ARateLimitedKeyGets429WithRetryAfter) {
  UseKeys();
  RateLimiter limiter(1, 3, env_);
  ctx_.rate_limiter = &limiter;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(Call("GET", "/v1/jobs", a_).status, 200) << i;
  HttpResponse limited = Call("GET", "/v1/jobs", a_);
  EXPECT_EQ(limited.status, 429);
  EXPECT_EQ(Body(limited)["type"], "urn:jampacker:problem:rate-limited");
  const std::string* retry = FindHeader(limited.headers, "Retry-After");
  ASSERT_NE(retry, nullptr);
  EXPECT_EQ(*retry, "1");
  EXPECT_EQ(Call("POST", "/v1/orders", a_, kOrder).status, 429);
  EXPECT_EQ(jobs_.Counts()->queued, 0) << "a limited request creates nothing";
  EXPECT_EQ(Call("GET", "/v1/jobs", b_).status, 200);
  env_.Advance(std::chrono::seconds(1));
  EXPECT_EQ(Call("GET", "/v1/jobs", a_).status, 200);
}

}  // namespace
}  // namespace jp::service
