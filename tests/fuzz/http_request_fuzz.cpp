// libFuzzer target: the HTTP request path without sockets. The input is raw bytes on a
// connection: Beast's request parser (the session's header and body limits) reads up to
// kMaxRequests pipelined requests from it; each goes through the router and, when it matches,
// the handlers (HandleRoute) over fresh in-memory job, session and cell stores, holding one
// succeeded pack job (kPlanJobId) so that pack lists, executions and observations can be
// reached. Event streams run into a sink that takes a few chunks. Ids, clocks and random bytes
// are deterministic per input (FuzzEnv), so seeds can name the jobs they create.
// Invariants: every request gets exactly one answer in time; no 5xx but 503 (client input must
// never be the server's fault); problem+json bodies are problem documents with the response's
// status; JSON bodies parse.
// Built twice: fuzz_http_request with keys off, fuzz_http_request_keys (JP_FUZZ_KEYS) as
// `serve --require-keys` with a rate limit, over a key store holding kFixtureKeys (tenant A owns
// the pack job). Its invariants besides: a route that needs a key never succeeds without a
// valid one (401 without, 401 for a revoked or unknown one), and tenant B never reaches tenant
// A's job. Keys live in their own Env, so the ids an input creates are the same in both builds.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <boost/asio/buffer.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "api/pack_order.h"
#include "service/http/auth.h"
#include "service/http/handlers_dispatch.h"
#include "service/http/handlers_sessions.h"
#include "service/http/metrics.h"
#include "service/http/rate_limiter.h"
#include "service/store/memory_cell_store.h"
#include "service/store/memory_job_store.h"
#include "service/store/memory_key_store.h"
#include "service/store/memory_session_store.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

using namespace jp::service;
namespace http = boost::beast::http;
using Clock = std::chrono::steady_clock;

constexpr int kMaxRequests = 8;
constexpr std::size_t kHeaderLimit = 16 * 1024;  // as service/http/http_session.cpp
constexpr std::int64_t kT0 = 1'700'000'000'000;
// A reply (or a stream's end) later than this is a hang, not a slow input.
constexpr std::chrono::seconds kHang{20};
// After this, waits (Prefer: wait) and streams are told the server is stopping, which ends them.
constexpr std::chrono::milliseconds kPatience{20};

const char kOrder[] = R"({"order_id": "PAL-1", "bin": {"size": [1200, 800, 1000]},
  "items": [{"sku": "CARTON", "size": [400, 300, 200], "quantity": 2}]})";

#ifdef JP_FUZZ_KEYS
constexpr bool kKeysOn = true;
#else
constexpr bool kKeysOn = false;
#endif
// The keys an input can present (`Authorization: Bearer <token>`, in http_request.dict).
struct FixtureKey {
  const char* name;
  const char* token;
  KeyScope scope;
  bool revoked;
};
constexpr FixtureKey kFixtureKeys[] = {
    {"tenant-a", "jpk_aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa",
     KeyScope::kOrders, false},
    {"tenant-b", "jpk_bbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbb",
     KeyScope::kOrders, false},
    {"admin", "jpk_cccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccc",
     KeyScope::kAdmin, false},
    {"revoked", "jpk_dddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddd",
     KeyScope::kAdmin, true},
};
// Requests a key may make per input before 429 (the clock stands still: no refill), fewer than
// kMaxRequests so that inputs reach the limit.
constexpr int kRateBurst = 5;

// The same ids on every run: a fixed clock and a counter for random bytes.
class FuzzEnv final : public Env {
 public:
  void Reset() {
    std::lock_guard<std::mutex> lock(mu_);
    counter_ = 0;
  }
  std::int64_t NowMs() override { return kT0; }
  void RandomBytes(void* out, std::size_t n) override {
    std::lock_guard<std::mutex> lock(mu_);
    auto* bytes = static_cast<std::uint8_t*>(out);
    for (std::size_t i = 0; i < n; ++i) bytes[i] = static_cast<std::uint8_t>(++counter_ * 37);
  }
  void SleepFor(std::chrono::milliseconds) override {}

 private:
  std::mutex mu_;
  std::uint64_t counter_ = 0;
};

// One answer (or one stream's end), awaited with a deadline.
class Latch {
 public:
  void Open() {
    std::lock_guard<std::mutex> lock(mu_);
    open_ = true;
    cv_.notify_all();
  }
  bool WaitFor(std::chrono::milliseconds d) {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, d, [&] { return open_; });
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool open_ = false;
};

// Takes a few chunks, then says the client left (as a closed socket does).
class FuzzSink final : public EventSink {
 public:
  void Write(std::string chunk, std::function<void(bool ok)> done) override {
    if (chunk.empty()) jp::fuzz::Fail("empty stream chunk");
    const bool more = ++writes_ < 4;
    if (!more) ended.Open();
    done(more);
  }
  void End() override { ended.Open(); }
  Latch ended;

 private:
  int writes_ = 0;
};

struct World {
  World() : pool(1), decisions(1) {
    config.wait_poll_ms = 1;
    config.sse_poll_ms = 1;
    config.sse_heartbeat_ms = 0;  // an idle stream writes a keepalive at once
    config.max_body_bytes = 1 << 20;
    ctx.env = &env;
    ctx.metrics = &metrics;
    ctx.config = &config;
    ctx.pool = &pool;
    ctx.decisions = &decisions;
    ctx.stopping = &stopping;
    jp::Result<std::string> packed = jp::api::PackOrder(kOrder, {});
    if (!packed.ok()) jp::fuzz::Fail("fixture order does not pack", packed.status().message());
    plan = *packed;
  }

  // Waits until both pools ran everything posted so far (one thread each: FIFO).
  void Drain() {
    for (StorePool* p : {&pool, &decisions}) {
      auto done = std::make_shared<Latch>();
      p->Post([done] { done->Open(); });
      if (!done->WaitFor(kHang)) jp::fuzz::Fail("a pool did not drain");
    }
  }

  FuzzEnv env;
  ServerConfig config;
  StorePool pool, decisions;
  Metrics metrics;
  std::atomic<bool> stopping{false};
  HandlerContext ctx;
  std::string plan;
  // JP_FUZZ_VERBOSE=1: each request and its answer on stderr (to check what a seed reaches).
  const bool verbose = std::getenv("JP_FUZZ_VERBOSE") != nullptr;
};

World& TheWorld() {
  static World* world = new World();  // never destroyed: pool threads outlive the last input
  return *world;
}

void CheckResponse(const HttpResponse& res, const HttpRequest& request) {
  const std::string what =
      request.method + " " + request.path + " -> " + std::to_string(res.status);
  if (res.status < 100 || res.status > 599) jp::fuzz::Fail("status out of range", what);
  if (res.status >= 500 && res.status != 503) jp::fuzz::Fail("server error", what + " " + res.body);
  if (res.stream) return;
  if (res.content_type == "application/problem+json") {
    nlohmann::json doc = nlohmann::json::parse(res.body, nullptr, false);
    if (!doc.is_object() || !doc.contains("type") || !doc.contains("title") ||
        doc.value("status", 0) != res.status) {
      jp::fuzz::Fail("not a problem document", what + " " + res.body);
    }
  } else if (res.content_type == "application/json") {
    if (nlohmann::json::parse(res.body, nullptr, false).is_discarded()) {
      jp::fuzz::Fail("JSON response does not parse", what);
    }
  }
}

// The stores of one input, holding the succeeded pack job kPlanJobId (tenant A's with keys on).
struct Stores {
  explicit Stores(World& w)
      : jobs(w.env), sessions(w.env), cells(w.env), keys(key_env), limiter(1, kRateBurst, w.env) {
    for (const FixtureKey& k : kFixtureKeys) {
      jp::Result<ApiKeyRecord> key = keys.Create(k.name, k.scope, ApiKeyDigest(k.token), kT0);
      if (!key.ok()) jp::fuzz::Fail("fixture key", key.status().message());
      if (k.revoked && !keys.Revoke(key->id, kT0).ok()) jp::fuzz::Fail("fixture key revoke");
      key_ids.push_back(key->id);
    }
    NewJob job;
    job.order_json = kOrder;
    job.order_id = "PAL-1";
    job.now_ms = kT0;
    if (kKeysOn) job.owner = key_ids[0];
    jp::Result<CreateResult> created = jobs.Create(job, 0);
    if (!created.ok()) jp::fuzz::Fail("fixture job", created.status().message());
    plan_job = created->job.id;
    if (!jobs.ClaimNext("fuzz", 10'000, kT0).ok() ||
        !jobs.Finish(plan_job, "fuzz", JobStatus::kSucceeded, w.plan, "", kT0).ok()) {
      jp::fuzz::Fail("fixture job does not finish");
    }
    w.ctx.store = &jobs;
    w.ctx.sessions = &sessions;
    w.ctx.cells = &cells;
    w.ctx.live_sessions = &live;
    w.ctx.keys = kKeysOn ? &keys : nullptr;
    w.ctx.rate_limiter = kKeysOn ? &limiter : nullptr;
  }
  MemoryJobStore jobs;
  MemorySessionStore sessions;
  MemoryCellStore cells;
  FuzzEnv key_env;  // its own counter: the keys do not shift the ids seeds name
  MemoryKeyStore keys;
  RateLimiter limiter;
  std::vector<std::string> key_ids;  // kFixtureKeys' ids, in order
  LiveSessions live;
  std::string plan_job;
};

// With keys on: what Authorize must have enforced for `request`, answered `status`.
void CheckAccess(const Stores& stores, const HttpRequest& request, const RouteMatch& match,
                 int status) {
  if (!kKeysOn || match.id == RouteId::kNone) return;
  if (match.id == RouteId::kHealthz || match.id == RouteId::kReadyz ||
      match.id == RouteId::kOpenApi) {
    return;  // open to all
  }
  const std::string what = request.method + " " + request.path + " -> " + std::to_string(status);
  if (!request.HasHeader("Authorization") && status != 401) {
    jp::fuzz::Fail("a route that needs a key answered without one", what);
  }
  const std::string& caller = request.caller.owner;
  if (caller == stores.key_ids[3]) jp::fuzz::Fail("the revoked key was admitted", what);
  if (caller == stores.key_ids[1] && match.job_id == stores.plan_job && status < 400) {
    jp::fuzz::Fail("tenant B reached tenant A's job", what);
  }
}

// Runs one request through the router and its handler; returns once it (and its stream) ended.
void Serve(World& w, const Stores& stores, HttpRequest& request) {  // Authorize sets .caller
  const auto start = Clock::now();
  RouteMatch match = Route(request.method, request.path);
  int status = match.error_status;
  if (match.id != RouteId::kNone) {
    auto answered = std::make_shared<Latch>();
    auto response = std::make_shared<std::optional<HttpResponse>>();
    auto calls = std::make_shared<std::atomic<int>>(0);
    HandleRoute(w.ctx, request, match, [answered, response, calls](HttpResponse res) {
      if (calls->fetch_add(1) > 0) jp::fuzz::Fail("a handler answered twice");
      *response = std::move(res);
      answered->Open();
    });
    // Answered before HandleRoute returned: the handler posted nothing to the pools.
    const bool synchronous = calls->load() > 0;
    if (!answered->WaitFor(kPatience)) {
      w.stopping = true;
      if (!answered->WaitFor(kHang))
        jp::fuzz::Fail("no answer", request.method + " " + request.path);
    }
    HttpResponse& res = **response;
    CheckResponse(res, request);
    status = res.status;
    if (w.verbose) {
      std::fprintf(stderr, "%s %s?%s -> %d %.200s\n", request.method.c_str(), request.path.c_str(),
                   request.query.c_str(), res.status, res.body.c_str());
    }
    const bool streamed = res.stream && request.method != "HEAD";
    if (streamed) {
      auto sink = std::make_shared<FuzzSink>();
      res.stream(sink);
      if (!sink->ended.WaitFor(kPatience)) {
        w.stopping = true;
        if (!sink->ended.WaitFor(kHang)) jp::fuzz::Fail("stream never ended", request.path);
      }
    }
    if (!synchronous || streamed) w.Drain();
    w.stopping = false;
    CheckAccess(stores, request, match, status);
  }
  w.metrics.RecordRequest(match.label_route, request.method, status == 0 ? 404 : status,
                          std::chrono::duration<double>(Clock::now() - start).count());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  World& w = TheWorld();
  w.env.Reset();
  Stores stores(w);
  std::fprintf(stderr, "http_request fuzz: the succeeded pack job is %s\n",
               stores.plan_job.c_str());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  World& w = TheWorld();
  w.env.Reset();
  Stores stores(w);
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (int n = 0; n < kMaxRequests && !rest.empty(); ++n) {
    http::request_parser<http::string_body> parser;
    parser.header_limit(kHeaderLimit);
    parser.body_limit(static_cast<std::uint64_t>(w.config.max_body_bytes));
    parser.eager(true);
    boost::beast::error_code ec;
    bool closed = false;
    while (!ec && !closed && !parser.is_done()) {
      const std::size_t used = parser.put(boost::asio::buffer(rest.data(), rest.size()), ec);
      rest.remove_prefix(used);
      if (ec == http::error::need_more) ec = {};
      if (ec || parser.is_done()) break;
      // Nothing more arrives (a body shorter than its Content-Length, too): the client closed.
      if (used == 0 || rest.empty()) {
        parser.put_eof(ec);
        closed = true;
      }
    }
    if (ec || !parser.is_done()) return 0;  // the session answers 400 and closes
    http::request<http::string_body> msg = parser.release();
    HttpRequest request;
    request.method = std::string(msg.method_string());
    std::string_view path, query;
    SplitTarget(msg.target(), &path, &query);
    request.path = std::string(path);
    request.query = std::string(query);
    for (const auto& field : msg) {
      request.headers.emplace_back(std::string(field.name_string()), std::string(field.value()));
    }
    request.body = std::move(msg.body());
    Serve(w, stores, request);
  }
  return 0;
}
