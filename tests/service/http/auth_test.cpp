// The auth hook's pieces and decisions, on the in-memory stores: key generation and digests, the
// Bearer parser, the constant-time compare, and Authorize's answer for every kind of caller
// (none, malformed, unknown, revoked, orders, admin; open routes; the rate limit; another
// tenant's resources). The handlers behind it are exercised through HandleRoute in
// handlers_dispatch_test.cpp, and the whole path over HTTP in tests/e2e/test_keys.py. Covers
// auth.cpp.
#include "service/http/auth.h"

#include <chrono>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "service/http/rate_limiter.h"
#include "service/store/memory_cell_store.h"
#include "service/store/memory_job_store.h"
#include "service/store/memory_key_store.h"
#include "service/store/memory_session_store.h"

namespace jp::service {
namespace {

using nlohmann::json;

constexpr std::int64_t kT0 = 1'700'000'000'000;

const std::string* Header(const HttpResponse& res, const std::string& name) {
  return FindHeader(res.headers, name);
}

TEST(ApiKeyTest, KeysAre256RandomBitsInHexBehindAPrefix) {
  std::set<std::string> keys;
  for (int i = 0; i < 100; ++i) {
    Result<std::string> key = GenerateApiKey();
    ASSERT_TRUE(key.ok());
    ASSERT_EQ(key->size(), 4u + 64u);
    EXPECT_EQ(key->substr(0, 4), "jpk_");
    EXPECT_EQ(key->find_first_not_of("0123456789abcdef", 4), std::string::npos);
    EXPECT_LE(key->size(), kMaxPresentedKeyBytes);
    keys.insert(*key);
  }
  EXPECT_EQ(keys.size(), 100u);
  // The digest is SHA-256 in lower-case hex (FIPS 180-2 "abc").
  EXPECT_EQ(ApiKeyDigest("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(ApiKeyTest, ConstantTimeEqualsComparesWholeContents) {
  EXPECT_TRUE(ConstantTimeEquals("", ""));
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "xbc"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abcd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", ""));
  const std::string a(64, 'a');
  std::string b = a;
  b[63] = 'b';
  EXPECT_FALSE(ConstantTimeEquals(a, b));
  EXPECT_TRUE(ConstantTimeEquals(std::string_view("x\0y", 3), std::string_view("x\0y", 3)));
  EXPECT_FALSE(ConstantTimeEquals(std::string_view("x\0y", 3), std::string_view("x\0z", 3)));
}

TEST(ApiKeyTest, BearerTokensAreParsedStrictly) {
  EXPECT_EQ(BearerToken("Bearer jpk_abc"), "jpk_abc");
  EXPECT_EQ(BearerToken("bearer jpk_abc"), "jpk_abc") << "the scheme is case-insensitive";
  EXPECT_EQ(BearerToken("BEARER   jpk_abc  "), "jpk_abc");
  EXPECT_EQ(BearerToken("Bearer a+b/c=="), "a+b/c==");
  for (const char* bad : {"", "Bearer", "Bearer ", "Bearer    ", "Basic dXNlcjpwYXNz",
                          "Bearerjpk_abc", "Bearer jpk abc", "Bearer jpk_\"abc\"", "Bearer =abc",
                          "Bearer a=b", "Token jpk_abc", "Bearer jpk_é"}) {
    EXPECT_EQ(BearerToken(bad), std::nullopt) << bad;
  }
  EXPECT_EQ(BearerToken("Bearer " + std::string(kMaxPresentedKeyBytes, 'a'))->size(),
            kMaxPresentedKeyBytes);
  EXPECT_EQ(BearerToken("Bearer " + std::string(kMaxPresentedKeyBytes + 1, 'a')), std::nullopt);
}

class AuthorizeTest : public ::testing::Test {
 protected:
  AuthorizeTest() {
    ctx_.store = &jobs_;
    ctx_.sessions = &sessions_;
    ctx_.cells = &cells_;
    ctx_.config = &config_;
    ctx_.env = &env_;
    ctx_.keys = &keys_;
  }

  // A new key of `scope`: its id and the key itself.
  std::pair<std::string, std::string> MakeKey(const std::string& name, KeyScope scope) {
    std::string key = *GenerateApiKey();
    Result<ApiKeyRecord> made = keys_.Create(name, scope, ApiKeyDigest(key), kT0);
    EXPECT_TRUE(made.ok()) << made.status().ToString();
    return {made->id, key};
  }
  HttpRequest WithKey(const std::string& key) {
    HttpRequest r;
    r.headers = {{"Authorization", "Bearer " + key}};
    return r;
  }
  std::optional<HttpResponse> Decide(HttpRequest& request, RouteId route,
                                     const std::string& id = "") {
    RouteMatch match;
    match.id = route;
    match.job_id = id;
    return Authorize(ctx_, request, match);
  }
  std::string JobOf(const std::string& owner, JobKind kind = JobKind::kPack) {
    NewJob j;
    j.kind = kind;
    j.order_json = "{}";
    j.owner = owner;
    j.now_ms = kT0;
    return jobs_.Create(j, 0)->job.id;
  }

  FakeEnv env_{kT0};
  ServerConfig config_;
  MemoryJobStore jobs_;
  MemorySessionStore sessions_;
  MemoryCellStore cells_;
  MemoryKeyStore keys_;
  HandlerContext ctx_;
};

TEST_F(AuthorizeTest, WithoutAKeyStoreNothingIsChecked) {
  ctx_.keys = nullptr;
  HttpRequest request = WithKey("jpk_whatever");
  const std::string theirs = JobOf("ksomeone");
  EXPECT_EQ(Decide(request, RouteId::kGetJob, theirs), std::nullopt);
  EXPECT_EQ(Decide(request, RouteId::kMetrics), std::nullopt);
  EXPECT_EQ(request.caller.owner, "");
  EXPECT_TRUE(request.caller.sees_all);
}

TEST_F(AuthorizeTest, NoKeyIs401WithABearerChallenge) {
  HttpRequest request;
  std::optional<HttpResponse> res = Decide(request, RouteId::kListJobs);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 401);
  EXPECT_EQ(res->content_type, "application/problem+json");
  EXPECT_EQ(json::parse(res->body)["type"], "urn:jampacker:problem:unauthorized");
  ASSERT_NE(Header(*res, "WWW-Authenticate"), nullptr);
  EXPECT_EQ(*Header(*res, "WWW-Authenticate"), "Bearer realm=\"jampacker\"");
}

TEST_F(AuthorizeTest, MalformedUnknownAndRevokedKeysAre401InvalidToken) {
  auto [id, key] = MakeKey("a", KeyScope::kOrders);
  std::string tampered = key;
  tampered.back() = tampered.back() == '0' ? '1' : '0';
  ASSERT_TRUE(keys_.Create("b", KeyScope::kOrders, ApiKeyDigest("jpk_revoked"), kT0).ok());
  ASSERT_TRUE(keys_.Revoke(keys_.FindByHash(ApiKeyDigest("jpk_revoked"))->id, kT0 + 1).ok());
  for (const std::string& header :
       {"Bearer " + tampered, std::string("Bearer jpk_revoked"), std::string("Basic abc"),
        std::string("Bearer"), "Bearer " + std::string(kMaxPresentedKeyBytes + 1, 'a'),
        "Bearer " + key + " extra"}) {
    HttpRequest request;
    request.headers = {{"Authorization", header}};
    std::optional<HttpResponse> res = Decide(request, RouteId::kListJobs);
    ASSERT_TRUE(res) << header;
    EXPECT_EQ(res->status, 401) << header;
    ASSERT_NE(Header(*res, "WWW-Authenticate"), nullptr);
    EXPECT_EQ(*Header(*res, "WWW-Authenticate"),
              "Bearer realm=\"jampacker\", error=\"invalid_token\"");
  }
  HttpRequest good = WithKey(key);
  EXPECT_EQ(Decide(good, RouteId::kListJobs), std::nullopt);
  EXPECT_EQ(good.caller.owner, id);
  EXPECT_FALSE(good.caller.sees_all);
  // Revoking takes effect on the next request.
  ASSERT_TRUE(keys_.Revoke(id, kT0 + 2).ok());
  HttpRequest after = WithKey(key);
  EXPECT_EQ(Decide(after, RouteId::kListJobs)->status, 401);
}

TEST_F(AuthorizeTest, HealthAndTheSpecAreOpenMetricsNeedsAdmin) {
  for (RouteId open : {RouteId::kHealthz, RouteId::kReadyz, RouteId::kOpenApi, RouteId::kViewer}) {
    HttpRequest none;
    EXPECT_EQ(Decide(none, open), std::nullopt);
  }
  HttpRequest none;
  EXPECT_EQ(Decide(none, RouteId::kMetrics)->status, 401);
  auto [orders_id, orders] = MakeKey("o", KeyScope::kOrders);
  HttpRequest by_orders = WithKey(orders);
  std::optional<HttpResponse> refused = Decide(by_orders, RouteId::kMetrics);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  EXPECT_NE(Header(*refused, "WWW-Authenticate")->find("insufficient_scope"), std::string::npos);
  auto [admin_id, admin] = MakeKey("root", KeyScope::kAdmin);
  HttpRequest by_admin = WithKey(admin);
  EXPECT_EQ(Decide(by_admin, RouteId::kMetrics), std::nullopt);
  EXPECT_EQ(by_admin.caller.owner, admin_id);
  EXPECT_TRUE(by_admin.caller.sees_all);
}

TEST_F(AuthorizeTest, AnotherTenantsResourcesAreAnsweredAsUnknownIds) {
  auto [a_id, a] = MakeKey("a", KeyScope::kOrders);
  auto [b_id, b] = MakeKey("b", KeyScope::kOrders);
  auto [admin_id, admin] = MakeKey("root", KeyScope::kAdmin);
  const std::string job = JobOf(a_id);
  const std::string execution = JobOf(a_id, JobKind::kExecute);
  const std::string session = sessions_.Create("{}", kT0, 0, a_id)->id;
  const std::string cell = cells_.Create("{}", kT0, a_id)->id;
  struct Case {
    RouteId route;
    std::string id;
    std::string unknown;
  };
  const Case cases[] = {
      {RouteId::kGetJob, job, "jnope"},
      {RouteId::kDeleteJob, job, "jnope"},
      {RouteId::kCancelJob, job, "jnope"},
      {RouteId::kJobEvents, job, "jnope"},
      {RouteId::kGetPackList, job, "jnope"},
      {RouteId::kGetBinPng, job, "jnope"},
      {RouteId::kGetBinSvg, job, "jnope"},
      {RouteId::kCreateExecution, job, "jnope"},
      {RouteId::kGetExecution, execution, "jnope"},
      {RouteId::kDeleteExecution, execution, "jnope"},
      {RouteId::kCancelExecution, execution, "jnope"},
      {RouteId::kExecutionTrajectory, execution, "jnope"},
      {RouteId::kPostObservation, execution, "jnope"},
      {RouteId::kGetSession, session, "snope"},
      {RouteId::kDeleteSession, session, "snope"},
      {RouteId::kSessionArrival, session, "snope"},
      {RouteId::kCloseSessionBin, session, "snope"},
      {RouteId::kGetCell, cell, "cnope"},
      {RouteId::kDeleteCell, cell, "cnope"},
  };
  for (const Case& c : cases) {
    const std::string label = RouteTemplate(c.route);
    HttpRequest owner = WithKey(a);
    EXPECT_EQ(Decide(owner, c.route, c.id), std::nullopt) << label;
    HttpRequest by_admin = WithKey(admin);
    EXPECT_EQ(Decide(by_admin, c.route, c.id), std::nullopt) << label;

    HttpRequest other = WithKey(b);
    std::optional<HttpResponse> hidden = Decide(other, c.route, c.id);
    ASSERT_TRUE(hidden) << label;
    EXPECT_EQ(hidden->status, 404) << label;
    // Byte for byte what an unknown id of the same length gets: nothing tells them apart.
    std::string unknown_id = c.id;
    unknown_id.replace(1, c.unknown.size() - 1, c.unknown.substr(1));
    HttpRequest other_again = WithKey(b);
    std::optional<HttpResponse> missing = Decide(other_again, c.route, unknown_id);
    ASSERT_TRUE(missing) << label;
    EXPECT_EQ(missing->status, 404) << label;
    json hidden_doc = json::parse(hidden->body), missing_doc = json::parse(missing->body);
    hidden_doc["detail"] = hidden_doc["detail"].get<std::string>().replace(
        hidden_doc["detail"].get<std::string>().find(c.id), c.id.size(), unknown_id);
    EXPECT_EQ(hidden_doc, missing_doc) << label;
  }
}

TEST_F(AuthorizeTest, EachKeyHasItsOwnRateLimitAnd429CarriesRetryAfter) {
  RateLimiter limiter(1, 2, env_);  // 2 at once, then one a second
  ctx_.rate_limiter = &limiter;
  auto [a_id, a] = MakeKey("a", KeyScope::kOrders);
  auto [b_id, b] = MakeKey("b", KeyScope::kOrders);
  for (int i = 0; i < 2; ++i) {
    HttpRequest request = WithKey(a);
    EXPECT_EQ(Decide(request, RouteId::kListJobs), std::nullopt) << i;
  }
  HttpRequest over = WithKey(a);
  std::optional<HttpResponse> limited = Decide(over, RouteId::kListJobs);
  ASSERT_TRUE(limited);
  EXPECT_EQ(limited->status, 429);
  EXPECT_EQ(limited->content_type, "application/problem+json");
  ASSERT_NE(Header(*limited, "Retry-After"), nullptr);
  EXPECT_EQ(*Header(*limited, "Retry-After"), "1");
  HttpRequest other = WithKey(b);
  EXPECT_EQ(Decide(other, RouteId::kListJobs), std::nullopt) << "b has its own bucket";
  HttpRequest health;
  EXPECT_EQ(Decide(health, RouteId::kHealthz), std::nullopt) << "open routes are not limited";
  HttpRequest unknown = WithKey("jpk_unknown");
  EXPECT_EQ(Decide(unknown, RouteId::kListJobs)->status, 401) << "no bucket for unknown keys";
  env_.Advance(std::chrono::milliseconds(1000));
  HttpRequest later = WithKey(a);
  EXPECT_EQ(Decide(later, RouteId::kListJobs), std::nullopt);
}

}  // namespace
}  // namespace jp::service
