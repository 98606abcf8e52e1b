// The real HTTP server in-process on an ephemeral port, with a MemoryJobStore and a WorkerPool,
// driven by a small Beast client and by raw sockets for hostile input.
// Covers what has no unit test of its own: http_server.cpp, http_listener.cpp (accept, connection
// limits, shedding), http_session.cpp (parsing, keep-alive, timeouts, protocol errors),
// http_store_pool.cpp, handlers_dispatch.cpp, handlers_ops.cpp, and the request paths of
// handlers_orders.cpp and handlers_jobs.cpp (their pure helpers have *_test.cpp files); tests/e2e
// drives the same code through the real binary.
#include <sys/socket.h>
#include <sys/time.h>

#include "service/http/http_server.h"

#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "service/store/memory_job_store.h"
#include "service/worker/worker_pool.h"

namespace jp::service {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kOrder =
    R"({"order_id":"PO-1","bin":{"size":[10,10,10]},"items":[{"sku":"A","size":[4,4,8],"quantity":3}]})";

struct Answer {
  int status = 0;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
  json Json() const { return json::parse(body); }
  std::string Header(const std::string& name) const {
    auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// One keep-alive connection.
class Client {
 public:
  explicit Client(int port) : stream_(ioc_) {
    stream_.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    // tcp_stream's expiry does not apply to blocking reads: a server that never answers must
    // fail the test, not hang it.
    timeval limit{30, 0};
    setsockopt(stream_.socket().native_handle(), SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
  }

  Answer Send(http::verb method, const std::string& target, const std::string& body = "",
              const std::map<std::string, std::string>& headers = {}) {
    http::request<http::string_body> req(method, target, 11);
    req.set(http::field::host, "127.0.0.1");
    bool has_type = false;
    for (const auto& [k, v] : headers) {
      req.set(k, v);
      has_type = has_type || Lower(k) == "content-type";
    }
    if (!body.empty() && !has_type) req.set(http::field::content_type, "application/json");
    req.body() = body;
    req.prepare_payload();
    stream_.expires_after(90s);
    http::write(stream_, req);
    http::response_parser<http::string_body> parser;
    parser.body_limit(64 << 20);
    if (method == http::verb::head) parser.skip(true);
    http::read(stream_, buffer_, parser);
    auto& res = parser.get();
    Answer a;
    a.status = res.result_int();
    for (const auto& f : res)
      a.headers[Lower(std::string(f.name_string()))] = std::string(f.value());
    a.body = res.body();
    return a;
  }

 private:
  asio::io_context ioc_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
};

// Writes raw bytes, then reads until the server closes (or `wait` passes); returns what arrived.
std::string RawExchange(int port, const std::string& bytes, std::chrono::milliseconds wait = 5s,
                        bool* closed = nullptr) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  beast::error_code ec;
  asio::write(stream, asio::buffer(bytes), ec);
  std::string got;
  char buf[4096];
  beast::error_code last;
  // Async reads, because tcp_stream's timeout does not apply to blocking ones.
  std::function<void(beast::error_code, std::size_t)> on_read = [&](beast::error_code rec,
                                                                    std::size_t n) {
    got.append(buf, n);
    last = rec;
    if (!rec) stream.async_read_some(asio::buffer(buf), on_read);
  };
  stream.expires_after(wait);
  stream.async_read_some(asio::buffer(buf), on_read);
  ioc.run();
  if (closed) *closed = last == asio::error::eof || last == asio::error::connection_reset;
  return got;
}

// Steps through `total` units slowly so tests can watch a running job; honours cancellation.
Result<std::string> SlowRunner(const std::string&, const RunOptions&, const ProgressFn& progress) {
  for (int i = 1; i <= 6; ++i) {
    std::this_thread::sleep_for(60ms);
    if (progress && !progress(i, 6)) return Status::Cancelled("canceled");
  }
  return std::string(R"({"bins":[],"unpacked":[]})");
}

struct Options {
  bool workers = true;
  bool slow = false;
  std::int64_t max_body = 64 * 1024;
  std::int64_t max_queue = 1000;
  int max_connections = 64;
  int max_per_client = 64;
  int header_timeout_ms = 400;
  int busy_idle_timeout_ms = 1000;
};

class TestServer {
 public:
  explicit TestServer(Options o = {}) {
    config_.port = 0;
    config_.access_log = false;
    config_.max_body_bytes = o.max_body;
    config_.max_queue = o.max_queue;
    config_.max_connections = o.max_connections;
    config_.max_connections_per_client = o.max_per_client;
    config_.busy_idle_timeout_ms = o.busy_idle_timeout_ms;
    config_.header_timeout_ms = o.header_timeout_ms;
    config_.read_timeout_ms = 400;
    config_.sse_heartbeat_ms = 150;
    config_.store_threads = 4;
    if (o.workers) {
      WorkerPoolOptions w;
      w.workers = 2;
      w.poll_interval = 20ms;
      w.heartbeat_interval = 10ms;
      if (o.slow) w.runner = SlowRunner;
      workers_ = std::make_unique<WorkerPool>(store_, w);
      workers_->Start();
    }
    server_ = std::make_unique<HttpServer>(config_, store_, workers_.get());
    Status s = server_->Start();
    EXPECT_TRUE(s.ok()) << s.ToString();
  }
  ~TestServer() {
    server_->Stop(1s);
    if (workers_) workers_->Stop(0ms);
  }
  int port() const { return server_->port(); }
  Client NewClient() const { return Client(port()); }
  HttpServer& server() { return *server_; }

 private:
  ServerConfig config_;
  MemoryJobStore store_;
  std::unique_ptr<WorkerPool> workers_;
  std::unique_ptr<HttpServer> server_;
};

void ExpectProblem(const Answer& a, int status, const std::string& slug) {
  EXPECT_EQ(a.status, status) << a.body;
  EXPECT_EQ(a.Header("content-type"), "application/problem+json") << a.body;
  json doc = json::parse(a.body, nullptr, false);
  ASSERT_TRUE(doc.is_object()) << a.body;
  EXPECT_EQ(doc["type"], "urn:jampacker:problem:" + slug) << a.body;
  EXPECT_EQ(doc["status"], status);
  EXPECT_TRUE(doc["title"].is_string());
  EXPECT_FALSE(a.Header("x-request-id").empty());
}

void ExpectHealthy(int port) {
  Client c(port);
  EXPECT_EQ(c.Send(http::verb::get, "/healthz").status, 200);
}

json WaitFinished(Client& c, const std::string& id) {
  for (int i = 0; i < 400; ++i) {
    Answer a = c.Send(http::verb::get, "/v1/jobs/" + id);
    json job = a.Json();
    std::string st = job["status"];
    if (st == "succeeded" || st == "failed" || st == "canceled") return job;
    std::this_thread::sleep_for(25ms);
  }
  ADD_FAILURE() << "job " << id << " did not finish";
  return {};
}

TEST(HttpServer, HealthReadyAndRequestIds) {
  TestServer s;
  Client c = s.NewClient();
  Answer a = c.Send(http::verb::get, "/healthz", "", {{"X-Request-Id", "abc-123"}});
  EXPECT_EQ(a.status, 200);
  EXPECT_EQ(a.Json(), json({{"status", "ok"}}));
  EXPECT_EQ(a.Header("x-request-id"), "abc-123");
  // Readiness is waited for with a deadline, never assumed (a loaded machine may be slow).
  for (const auto deadline = std::chrono::steady_clock::now() + 20s;;) {
    a = c.Send(http::verb::get, "/readyz", "", {{"X-Request-Id", "bad id with spaces"}});
    if (a.status == 200 || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(a.status, 200) << a.body;
  EXPECT_EQ(a.Json(), json({{"status", "ready"}, {"workers", 2}}));
  EXPECT_FALSE(a.Header("x-request-id").empty());
  EXPECT_NE(a.Header("x-request-id"), "bad id with spaces");
}

TEST(HttpServer, NotReadyWithoutWorkers) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  ExpectProblem(c.Send(http::verb::get, "/readyz"), 503, "not-ready");
}

TEST(HttpServer, PostAndWaitReturnsThePlan) {
  TestServer s;
  Client c = s.NewClient();
  Answer a = c.Send(http::verb::post, "/v1/orders", kOrder, {{"Prefer", "wait=20"}});
  ASSERT_EQ(a.status, 200) << a.body;
  EXPECT_EQ(a.Header("preference-applied"), "wait=20");
  json job = a.Json();
  EXPECT_EQ(job["status"], "succeeded");
  EXPECT_EQ(job["order_id"], "PO-1");
  EXPECT_TRUE(job["result"].is_object());
  EXPECT_EQ(a.Header("location"), "/v1/jobs/" + job["id"].get<std::string>());
}

TEST(HttpServer, PostThenPollWithEtag) {
  TestServer s;
  Client c = s.NewClient();
  Answer a = c.Send(http::verb::post, "/v1/orders", kOrder);
  ASSERT_EQ(a.status, 202) << a.body;
  json job = a.Json();
  std::string id = job["id"];
  EXPECT_EQ(a.Header("location"), "/v1/jobs/" + id);
  EXPECT_EQ(a.Header("retry-after"), "1");
  EXPECT_FALSE(job.contains("result"));

  job = WaitFinished(c, id);
  EXPECT_EQ(job["status"], "succeeded");
  Answer got = c.Send(http::verb::get, "/v1/jobs/" + id);
  ASSERT_EQ(got.status, 200);
  EXPECT_TRUE(got.Json()["result"].is_object());
  EXPECT_EQ(got.Header("retry-after"), "");
  std::string etag = got.Header("etag");
  ASSERT_EQ(etag.substr(0, id.size() + 2), "\"" + id + ".");

  Answer cached = c.Send(http::verb::get, "/v1/jobs/" + id, "", {{"If-None-Match", etag}});
  EXPECT_EQ(cached.status, 304);
  EXPECT_EQ(cached.body, "");
  EXPECT_EQ(cached.Header("etag"), etag);
  EXPECT_EQ(c.Send(http::verb::get, "/v1/jobs/" + id, "", {{"If-None-Match", "\"other\""}}).status,
            200);
  ExpectProblem(c.Send(http::verb::get, "/v1/jobs/jdoesnotexist"), 404, "not-found");
}

TEST(HttpServer, ListPagesNewestFirst) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) {
    Answer a = c.Send(http::verb::post, "/v1/orders", kOrder);
    ASSERT_EQ(a.status, 202);
    ids.push_back(a.Json()["id"]);
    std::this_thread::sleep_for(3ms);  // distinct created_at
  }
  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    std::string target = "/v1/jobs?limit=2" + (token.empty() ? "" : "&page_token=" + token);
    Answer a = c.Send(http::verb::get, target);
    ASSERT_EQ(a.status, 200) << a.body;
    json doc = a.Json();
    ASSERT_LE(doc["jobs"].size(), 2u);
    for (const json& j : doc["jobs"]) {
      EXPECT_FALSE(j.contains("result"));
      seen.push_back(j["id"]);
    }
    token = doc["next_page_token"].is_null() ? "" : doc["next_page_token"].get<std::string>();
    ASSERT_LT(++pages, 10);
  } while (!token.empty());
  EXPECT_EQ(seen, std::vector<std::string>(ids.rbegin(), ids.rend()));

  Answer queued = c.Send(http::verb::get, "/v1/jobs?status=queued");
  EXPECT_EQ(queued.Json()["jobs"].size(), 5u);
  EXPECT_TRUE(queued.Json()["next_page_token"].is_null());
  EXPECT_EQ(c.Send(http::verb::get, "/v1/jobs?status=succeeded").Json()["jobs"].size(), 0u);

  Answer bad = c.Send(http::verb::get, "/v1/jobs?limit=0&status=done");
  ExpectProblem(bad, 400, "bad-request");
  EXPECT_EQ(bad.Json()["errors"].size(), 2u);
  EXPECT_EQ(bad.Json()["errors"][0]["pointer"], "/query/limit");
  EXPECT_EQ(bad.Json()["errors"][1]["pointer"], "/query/status");
  ExpectProblem(c.Send(http::verb::get, "/v1/jobs?limit=101"), 400, "bad-request");
  Answer token_bad = c.Send(http::verb::get, "/v1/jobs?page_token=garbage");
  ExpectProblem(token_bad, 400, "bad-request");
  EXPECT_EQ(token_bad.Json()["errors"][0]["pointer"], "/query/page_token");
}

TEST(HttpServer, CancelAndDeleteQueuedJob) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  std::string id = c.Send(http::verb::post, "/v1/orders", kOrder).Json()["id"];
  ExpectProblem(c.Send(http::verb::delete_, "/v1/jobs/" + id), 409, "not-deletable");
  Answer a = c.Send(http::verb::post, "/v1/jobs/" + id + "/cancel");
  ASSERT_EQ(a.status, 200) << a.body;
  EXPECT_EQ(a.Json()["status"], "canceled");
  ExpectProblem(c.Send(http::verb::post, "/v1/jobs/" + id + "/cancel"), 409, "not-cancelable");
  Answer del = c.Send(http::verb::delete_, "/v1/jobs/" + id);
  EXPECT_EQ(del.status, 204);
  EXPECT_EQ(del.body, "");
  ExpectProblem(c.Send(http::verb::delete_, "/v1/jobs/" + id), 404, "not-found");
  ExpectProblem(c.Send(http::verb::post, "/v1/jobs/" + id + "/cancel"), 404, "not-found");
}

TEST(HttpServer, CancelRunningJob) {
  TestServer s({.slow = true});
  Client c = s.NewClient();
  std::string id = c.Send(http::verb::post, "/v1/orders", kOrder).Json()["id"];
  for (int i = 0;
       i < 100 && c.Send(http::verb::get, "/v1/jobs/" + id).Json()["status"] != "running"; ++i) {
    std::this_thread::sleep_for(10ms);
  }
  Answer a = c.Send(http::verb::post, "/v1/jobs/" + id + "/cancel");
  ASSERT_EQ(a.status, 202) << a.body;
  EXPECT_EQ(WaitFinished(c, id)["status"], "canceled");
}

TEST(HttpServer, EventStreamUntilFinished) {
  TestServer s({.slow = true});
  Client c = s.NewClient();
  std::string id = c.Send(http::verb::post, "/v1/orders", kOrder).Json()["id"];
  Answer events = c.Send(http::verb::get, "/v1/jobs/" + id + "/events");
  ASSERT_EQ(events.status, 200);
  EXPECT_EQ(events.Header("content-type"), "text/event-stream");
  // Events in order of version, the last one finished.
  std::vector<json> data;
  std::vector<long> versions;
  std::size_t at = 0;
  while ((at = events.body.find("id: ", at)) != std::string::npos) {
    std::size_t end = events.body.find("\n\n", at);
    ASSERT_NE(end, std::string::npos);
    std::string block = events.body.substr(at, end - at);
    versions.push_back(std::stol(block.substr(4)));
    EXPECT_NE(block.find("\nevent: status\ndata: "), std::string::npos) << block;
    data.push_back(json::parse(block.substr(block.find("data: ") + 6)));
    at = end;
  }
  ASSERT_GE(data.size(), 2u) << events.body;
  EXPECT_TRUE(std::is_sorted(versions.begin(), versions.end()));
  EXPECT_EQ(data.back()["status"], "succeeded");
  EXPECT_FALSE(data.back().contains("result"));

  // Resuming at the final version closes at once without events; the connection stays usable.
  Answer resumed = c.Send(http::verb::get, "/v1/jobs/" + id + "/events", "",
                          {{"Last-Event-ID", std::to_string(versions.back())}});
  EXPECT_EQ(resumed.status, 200);
  EXPECT_EQ(resumed.body, "");
  Answer again = c.Send(http::verb::get, "/v1/jobs/" + id + "/events", "",
                        {{"Last-Event-ID", std::to_string(versions.back() - 1)}});
  EXPECT_EQ(again.body.find("id: " + std::to_string(versions.back())), 0u);
  // Last-Event-ID 0 replays the whole log: seqs 1, 2, 3, ... without a gap, ending finished.
  Answer whole =
      c.Send(http::verb::get, "/v1/jobs/" + id + "/events", "", {{"Last-Event-ID", "0"}});
  long expect_seq = 1;
  for (at = 0; (at = whole.body.find("id: ", at)) != std::string::npos; ++expect_seq) {
    EXPECT_EQ(std::stol(whole.body.substr(at + 4)), expect_seq);
    at = whole.body.find("\n\n", at);
    ASSERT_NE(at, std::string::npos);
  }
  EXPECT_EQ(expect_seq - 1, versions.back()) << whole.body;
  ExpectProblem(c.Send(http::verb::get, "/v1/jobs/jnope/events"), 404, "not-found");
}

TEST(HttpServer, EventStreamKeepalivesWhileNothingChanges) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  std::string id = c.Send(http::verb::post, "/v1/orders", kOrder).Json()["id"];
  // The job stays queued: one event, then a keepalive comment every 150 ms.
  std::string got =
      RawExchange(s.port(), "GET /v1/jobs/" + id + "/events HTTP/1.1\r\nHost: x\r\n\r\n", 700ms);
  EXPECT_EQ(got.rfind("HTTP/1.1 200", 0), 0u) << got;
  EXPECT_NE(got.find("Transfer-Encoding: chunked"), std::string::npos) << got;
  EXPECT_NE(got.find("event: status\ndata: "), std::string::npos) << got;
  EXPECT_NE(got.find(": keepalive\n\n"), std::string::npos) << got;
}

TEST(HttpServer, OrderErrors) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  ExpectProblem(c.Send(http::verb::post, "/v1/orders", kOrder, {{"Content-Type", "text/plain"}}),
                415, "unsupported-media-type");
  EXPECT_EQ(c.Send(http::verb::post, "/v1/orders", kOrder,
                   {{"Content-Type", "application/json; charset=utf-8"}})
                .status,
            202);
  ExpectProblem(c.Send(http::verb::post, "/v1/orders", "{\"bin\": "), 400, "malformed-json");
  Answer invalid = c.Send(http::verb::post, "/v1/orders",
                          R"({"bin":{"size":[10,10,10]},"items":[{"sku":"A","size":[0,4,8]}]})");
  ExpectProblem(invalid, 422, "validation");
  ASSERT_TRUE(invalid.Json()["errors"].is_array());
  EXPECT_EQ(invalid.Json()["errors"][0]["pointer"].get<std::string>().rfind("/items/0/size", 0), 0u)
      << invalid.body;
  ExpectProblem(c.Send(http::verb::post, "/v1/orders", std::string(70 * 1024, ' ')), 413,
                "body-too-large");
}

// A VMAC order.xml (README of ../shared/data/vmac): one EUR pallet, two boxes of one article.
const std::string kVmacOrder =
    "<Message><PalletInit><Pallets><Pallet><PalletNumber>1</PalletNumber>"
    "<Description>EUR</Description><Dimensions><Length>1200</Length><Width>800</Width>"
    "<MaxLoadHeight>1000</MaxLoadHeight><MaxLoadWeight>500000</MaxLoadWeight></Dimensions>"
    "<Overhang><Length>0</Length><Width>0</Width></Overhang><SecurityMargins><Length>0</Length>"
    "<Width>0</Width></SecurityMargins></Pallet></Pallets></PalletInit><Order><ID>7</ID>"
    "<Description>two boxes</Description><Restrictions><FamilyGrouping>False</FamilyGrouping>"
    "<Ranking>False</Ranking></Restrictions><OrderLines><OrderLine><OrderLineNo>1</OrderLineNo>"
    "<Article><ID>11</ID><Description>carton</Description><Type>1</Type><Length>400</Length>"
    "<Width>300</Width><Height>200</Height><Weight>5000</Weight><Family>1</Family></Article>"
    "<Barcodes><Barcode>B-1</Barcode><Barcode>B-2</Barcode></Barcodes></OrderLine></OrderLines>"
    "</Order></Message>";

std::size_t Count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1))
    ++n;
  return n;
}

TEST(HttpServer, VmacOrderXmlAndPackList) {
  TestServer s;
  Client c = s.NewClient();
  const std::map<std::string, std::string> xml = {{"Content-Type", "application/xml"},
                                                  {"Prefer", "wait=20"}};
  Answer a = c.Send(http::verb::post, "/v1/orders", kVmacOrder, xml);
  ASSERT_EQ(a.status, 200) << a.body;
  const json job = a.Json();
  EXPECT_EQ(job["status"], "succeeded") << a.body;
  EXPECT_EQ(job["result"]["stats"]["placed"], 2) << a.body;
  Answer list =
      c.Send(http::verb::get, "/v1/jobs/" + job["id"].get<std::string>() + "/packlist.xml");
  ASSERT_EQ(list.status, 200) << list.body;
  EXPECT_EQ(list.Header("content-type"), "application/xml");
  EXPECT_EQ(Count(list.body, "<Package>"), 2u) << list.body;
  EXPECT_NE(list.body.find("B-1"), std::string::npos) << list.body;
  EXPECT_NE(list.body.find("B-2"), std::string::npos) << list.body;

  // A JSON order has a pack list too.
  a = c.Send(http::verb::post, "/v1/orders", kOrder, {{"Prefer", "wait=20"}});
  ASSERT_EQ(a.status, 200) << a.body;
  list = c.Send(http::verb::get, "/v1/jobs/" + a.Json()["id"].get<std::string>() + "/packlist.xml");
  ASSERT_EQ(list.status, 200) << list.body;
  EXPECT_EQ(Count(list.body, "<Package>"), 3u) << list.body;

  ExpectProblem(c.Send(http::verb::get, "/v1/jobs/jnope/packlist.xml"), 404, "not-found");
}

TEST(HttpServer, VmacOrderErrors) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  const std::map<std::string, std::string> xml = {{"Content-Type", "text/xml"}};
  ExpectProblem(c.Send(http::verb::post, "/v1/orders", "<Message><Order>", xml), 400,
                "malformed-xml");
  std::string bad = kVmacOrder;
  bad.replace(bad.find("<Length>400</Length>"), 20, "<Length>-4</Length>");
  Answer invalid = c.Send(http::verb::post, "/v1/orders", bad, xml);
  ExpectProblem(invalid, 422, "validation");
  ASSERT_TRUE(invalid.Json()["errors"].is_array()) << invalid.body;
  const std::string pointer = invalid.Json()["errors"][0]["pointer"];
  EXPECT_EQ(pointer.rfind("/Message/Order/OrderLines/OrderLine", 0), 0u) << invalid.body;
  EXPECT_NE(pointer.find("/Article/Length"), std::string::npos) << invalid.body;
  // Accepted but not planned yet (no workers): no pack list yet.
  Answer queued = c.Send(http::verb::post, "/v1/orders", kVmacOrder, xml);
  ASSERT_EQ(queued.status, 202) << queued.body;
  ExpectProblem(c.Send(http::verb::get,
                       "/v1/jobs/" + queued.Json()["id"].get<std::string>() + "/packlist.xml"),
                409, "no-plan");
}

TEST(HttpServer, RoutingErrors) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  ExpectProblem(c.Send(http::verb::get, "/nope"), 404, "not-found");
  Answer a = c.Send(http::verb::put, "/v1/jobs/j1");
  ExpectProblem(a, 405, "method-not-allowed");
  EXPECT_EQ(a.Header("allow"), "GET, HEAD, DELETE");
  Answer b = c.Send(http::verb::get, "/v1/orders");
  ExpectProblem(b, 405, "method-not-allowed");
  EXPECT_EQ(b.Header("allow"), "POST");
}

TEST(HttpServer, IdempotencyKey) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  Answer first = c.Send(http::verb::post, "/v1/orders", kOrder, {{"Idempotency-Key", "k-1"}});
  ASSERT_EQ(first.status, 202);
  EXPECT_EQ(first.Header("idempotency-replayed"), "");
  Answer again = c.Send(http::verb::post, "/v1/orders", kOrder, {{"Idempotency-Key", "k-1"}});
  EXPECT_EQ(again.status, 202);
  EXPECT_EQ(again.Header("idempotency-replayed"), "true");
  EXPECT_EQ(again.Json()["id"], first.Json()["id"]);
  std::string other = kOrder;
  other.replace(other.find("PO-1"), 4, "PO-2");
  ExpectProblem(c.Send(http::verb::post, "/v1/orders", other, {{"Idempotency-Key", "k-1"}}), 422,
                "idempotency-key-reuse");
  ExpectProblem(
      c.Send(http::verb::post, "/v1/orders", kOrder, {{"Idempotency-Key", std::string(256, 'x')}}),
      400, "bad-request");
}

TEST(HttpServer, QueueFull) {
  TestServer s({.workers = false, .max_queue = 1});
  Client c = s.NewClient();
  EXPECT_EQ(c.Send(http::verb::post, "/v1/orders", kOrder).status, 202);
  Answer full = c.Send(http::verb::post, "/v1/orders", kOrder);
  ExpectProblem(full, 503, "queue-full");
  EXPECT_FALSE(full.Header("retry-after").empty());
}

TEST(HttpServer, MetricsAndOpenApi) {
  TestServer s;
  Client c = s.NewClient();
  c.Send(http::verb::get, "/v1/jobs/jx");
  c.Send(http::verb::get, "/healthz");
  Answer m = c.Send(http::verb::get, "/metrics");
  ASSERT_EQ(m.status, 200);
  EXPECT_EQ(m.Header("content-type").rfind("text/plain; version=0.0.4", 0), 0u);
  EXPECT_NE(
      m.body.find(
          R"(jampacker_http_requests_total{route="/v1/jobs/{id}",method="GET",status="404"} 1)"),
      std::string::npos)
      << m.body;
  EXPECT_NE(m.body.find("jampacker_http_request_duration_seconds_bucket{route=\"/healthz\""),
            std::string::npos);
  EXPECT_NE(m.body.find("jampacker_jobs{state=\"queued\"} 0"), std::string::npos);
  EXPECT_NE(m.body.find("jampacker_queue_depth 0"), std::string::npos);
  EXPECT_NE(m.body.find("jampacker_workers_total 2"), std::string::npos);
  EXPECT_NE(m.body.find("jampacker_workers_busy "), std::string::npos);
  EXPECT_EQ(m.body.find("/v1/jobs/jx"), std::string::npos);  // templates, never raw paths

  Answer spec = c.Send(http::verb::get, "/openapi.yaml");
  ASSERT_EQ(spec.status, 200);
  EXPECT_EQ(spec.Header("content-type"), "application/yaml");
  EXPECT_EQ(spec.body.rfind("openapi:", 0), 0u);
}

TEST(HttpServer, KeepAliveServesManyRequestsOnOneConnection) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  for (int i = 0; i < 50; ++i) ASSERT_EQ(c.Send(http::verb::get, "/healthz").status, 200);
}

TEST(HttpServer, HostileInputNeverStopsTheServer) {
  TestServer s({.workers = false});
  const int port = s.port();

  // Garbage bytes: a 400 problem (or a close), never a crash.
  std::string got = RawExchange(port, std::string("\x00\xff\x13garbage\r\n\r\n", 15));
  EXPECT_TRUE(got.empty() || got.rfind("HTTP/1.1 400", 0) == 0) << got;
  ExpectHealthy(port);

  // A 100 MB body announced: 413 from the header alone, nothing buffered.
  got = RawExchange(port,
                    "POST /v1/orders HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                    "Content-Length: 104857600\r\n\r\n{\"bin\":");
  EXPECT_EQ(got.rfind("HTTP/1.1 413", 0), 0u) << got;
  ExpectHealthy(port);

  // A chunked body that grows past the limit: 413 once the limit is crossed.
  std::string chunked =
      "POST /v1/orders HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Transfer-Encoding: chunked\r\n\r\n";
  for (int i = 0; i < 20; ++i) chunked += "1000\r\n" + std::string(4096, ' ') + "\r\n";
  got = RawExchange(port, chunked);
  EXPECT_EQ(got.rfind("HTTP/1.1 413", 0), 0u) << got.substr(0, 200);
  ExpectHealthy(port);

  // Deeply nested JSON: rejected as a bad order, not a stack overflow.
  {
    Client c(port);
    Answer a = c.Send(http::verb::post, "/v1/orders",
                      std::string(30000, '[') + std::string(30000, ']'));  // within the body limit
    EXPECT_TRUE(a.status == 400 || a.status == 422) << a.status;
  }
  ExpectHealthy(port);

  // Huge header: 400 and close.
  got = RawExchange(port,
                    "GET /healthz HTTP/1.1\r\nX-Big: " + std::string(64 * 1024, 'a') + "\r\n\r\n");
  EXPECT_TRUE(got.empty() || got.rfind("HTTP/1.1 400", 0) == 0) << got.substr(0, 100);
  ExpectHealthy(port);

  // Slowloris: an unfinished header is dropped after --header-timeout-ms (400 ms here).
  auto start = std::chrono::steady_clock::now();
  bool closed = false;
  got = RawExchange(port, "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: 1", 5s, &closed);
  EXPECT_TRUE(closed);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
  // A body that never completes gets 408 after --read-timeout-ms, then the connection closes.
  start = std::chrono::steady_clock::now();
  got = RawExchange(port,
                    "POST /v1/orders HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                    "Content-Length: 1000\r\n\r\n{",
                    5s, &closed);
  EXPECT_TRUE(closed);
  EXPECT_EQ(got.rfind("HTTP/1.1 408", 0), 0u) << got;
  EXPECT_NE(got.find("urn:jampacker:problem:request-timeout"), std::string::npos) << got;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
  ExpectHealthy(port);

  // Expect: 100-continue gets an interim answer before the body is sent.
  got = RawExchange(port,
                    "POST /v1/orders HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                    "Expect: 100-continue\r\nContent-Length: 1\r\nConnection: close\r\n\r\n",
                    1s);
  EXPECT_EQ(got.rfind("HTTP/1.1 100 Continue", 0), 0u) << got;
}

TEST(HttpServer, RefusesConnectionsBeyondTheLimitWith503) {
  TestServer s({.workers = false, .max_connections = 2});
  Client a = s.NewClient(), b = s.NewClient();
  EXPECT_EQ(a.Send(http::verb::get, "/healthz").status, 200);
  EXPECT_EQ(b.Send(http::verb::get, "/healthz").status, 200);
  bool closed = false;
  std::string got = RawExchange(s.port(), "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n", 2s, &closed);
  EXPECT_TRUE(closed);
  EXPECT_EQ(got.rfind("HTTP/1.1 503", 0), 0u) << got;
  EXPECT_NE(got.find("Retry-After: 1\r\n"), std::string::npos) << got;
  EXPECT_NE(got.find("urn:jampacker:problem:too-many-connections"), std::string::npos) << got;
  EXPECT_EQ(a.Send(http::verb::get, "/healthz").status, 200);
}

TEST(HttpServer, CapsConnectionsPerClientAddress) {
  TestServer s({.workers = false, .max_connections = 64, .max_per_client = 3});
  std::deque<Client> held;  // Client cannot move
  for (int i = 0; i < 3; ++i) {
    held.emplace_back(s.port());
    EXPECT_EQ(held.back().Send(http::verb::get, "/healthz").status, 200);
  }
  bool closed = false;
  std::string got = RawExchange(s.port(), "", 2s, &closed);  // answered without a request
  EXPECT_TRUE(closed);
  EXPECT_EQ(got.rfind("HTTP/1.1 503", 0), 0u) << got;
  EXPECT_NE(got.find("--max-connections-per-client 3"), std::string::npos) << got;
  held.pop_back();  // a closed connection frees its place
  for (int i = 0; i < 100; ++i) {
    got = RawExchange(s.port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    if (got.rfind("HTTP/1.1 200", 0) == 0) break;
    std::this_thread::sleep_for(20ms);  // the server may not have seen the close yet
  }
  EXPECT_EQ(got.rfind("HTTP/1.1 200", 0), 0u) << got;
}

TEST(HttpServer, ShedsIdleConnectionsNearTheLimit) {
  // 4 of 4 connections open is above 3/4: idle ones are closed after busy_idle_timeout_ms,
  // long before the 60 s header timeout, until no more than 3/4 are open.
  TestServer s({.workers = false,
                .max_connections = 4,
                .max_per_client = 100,
                .header_timeout_ms = 60'000,
                .busy_idle_timeout_ms = 200});
  auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> idle;
  std::vector<int> closed_after_ms(4, -1);
  for (int i = 0; i < 4; ++i) {
    idle.emplace_back([&, i] {
      bool closed = false;
      RawExchange(s.port(), "", 4s, &closed);
      auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
          std::chrono::steady_clock::now() - start);
      if (closed) closed_after_ms[i] = static_cast<int>(ms.count());
    });
  }
  for (auto& t : idle) t.join();
  int shed = 0;
  for (int ms : closed_after_ms) {
    if (ms < 0) continue;
    ++shed;
    EXPECT_GE(ms, 150);
    EXPECT_LT(ms, 3500);
  }
  EXPECT_EQ(shed, 1);  // shedding stops once no more than 3 of 4 are open
  // Far from the limit nobody is shed: one idle connection outlives busy_idle_timeout_ms.
  bool closed = false;
  RawExchange(s.port(), "", 1s, &closed);
  EXPECT_FALSE(closed);
}

TEST(HttpServer, HeadIsGetWithoutTheBody) {
  TestServer s({.workers = false});
  Client c = s.NewClient();
  Answer get = c.Send(http::verb::get, "/healthz");
  Answer head = c.Send(http::verb::head, "/healthz");
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.body, "");
  EXPECT_EQ(head.Header("content-length"), std::to_string(get.body.size()));
  EXPECT_EQ(head.Header("content-type"), get.Header("content-type"));
  // The connection stays usable: no stray body bytes were sent.
  EXPECT_EQ(c.Send(http::verb::get, "/healthz").body, get.body);
  std::string id = c.Send(http::verb::post, "/v1/orders", kOrder).Json()["id"];
  Answer job = c.Send(http::verb::head, "/v1/jobs/" + id);
  EXPECT_EQ(job.status, 200);
  EXPECT_FALSE(job.Header("etag").empty());
  EXPECT_EQ(job.Header("content-length"),
            std::to_string(c.Send(http::verb::get, "/v1/jobs/" + id).body.size()));
  Answer events = c.Send(http::verb::head, "/v1/jobs/" + id + "/events");
  EXPECT_EQ(events.status, 200);
  EXPECT_EQ(events.Header("content-type"), "text/event-stream");
  EXPECT_EQ(events.body, "");
  EXPECT_EQ(c.Send(http::verb::head, "/v1/jobs/jnope").status, 404);
  EXPECT_EQ(c.Send(http::verb::get, "/healthz").status, 200);
}

TEST(HttpServer, ProtocolErrors) {
  TestServer s({.workers = false});
  const int port = s.port();
  std::string got = RawExchange(port, "BREW /healthz HTTP/1.1\r\nHost: x\r\n\r\n", 2s);
  EXPECT_EQ(got.rfind("HTTP/1.1 501", 0), 0u) << got;
  got = RawExchange(port, "GET /healthz HTTP/1.1\r\n\r\n", 2s);
  EXPECT_EQ(got.rfind("HTTP/1.1 400", 0), 0u) << got;
  got = RawExchange(port, "GET /healthz HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n", 2s);
  EXPECT_EQ(got.rfind("HTTP/1.1 400", 0), 0u) << got;
  got = RawExchange(port, "GET /healthz HTTP/1.0\r\n\r\n", 2s);  // 1.0 needs no Host
  EXPECT_EQ(got.rfind("HTTP/1.1 200", 0), 0u) << got;
  got = RawExchange(port, "GET http://127.0.0.1/healthz HTTP/1.1\r\nHost: x\r\n\r\n", 2s);
  EXPECT_EQ(got.rfind("HTTP/1.1 200", 0), 0u) << got;
  got = RawExchange(port, "GET /v1/jobs/%zz HTTP/1.1\r\nHost: x\r\n\r\n", 2s);
  EXPECT_EQ(got.rfind("HTTP/1.1 400", 0), 0u) << got;
  // An unfinished header gets 408 after the header timeout (400 ms here).
  bool closed = false;
  got = RawExchange(port, "GET /healthz HTTP/1.1\r\nHost: x\r\n", 5s, &closed);
  EXPECT_TRUE(closed);
  EXPECT_EQ(got.rfind("HTTP/1.1 408", 0), 0u) << got;
  // An idle connection that sent nothing is closed without an answer.
  got = RawExchange(port, "", 5s, &closed);
  EXPECT_TRUE(closed);
  EXPECT_EQ(got, "");
}

TEST(HttpServer, StopEndsWaitsAndStreams) {
  TestServer s({.slow = true});
  Client c = s.NewClient();
  std::string id = c.Send(http::verb::post, "/v1/orders", kOrder).Json()["id"];
  std::thread waiter([&] {
    Client w = s.NewClient();
    Answer a = w.Send(http::verb::post, "/v1/orders", kOrder, {{"Prefer", "wait=30"}});
    EXPECT_TRUE(a.status == 202 || a.status == 200);
  });
  std::thread streamer([&] {
    Client e = s.NewClient();
    EXPECT_EQ(e.Send(http::verb::get, "/v1/jobs/" + id + "/events").status, 200);
  });
  std::this_thread::sleep_for(150ms);
  auto start = std::chrono::steady_clock::now();
  s.server().Stop(5s);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
  waiter.join();
  streamer.join();
}

}  // namespace
}  // namespace jp::service
