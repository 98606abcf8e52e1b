#include "service/http/http_session.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "service/common/log.h"
#include "service/http/handlers_dispatch.h"
#include "service/http/problem.h"
#include "service/http/router.h"

namespace jp::service {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kHeaderLimit = 16 * 1024;
// After a 413 whose body was never read, keep reading (and discarding) for a while so the client
// sees the response instead of a connection reset.
constexpr std::chrono::seconds kLingerTime{5};
constexpr std::size_t kLingerMaxBytes = 256u << 20;

bool IsSafeRequestId(std::string_view id) {
  if (id.empty() || id.size() > 128) return false;
  for (char c : id) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '-' || c == '_' || c == '.' || c == ':' || c == '~';
    if (!ok) return false;
  }
  return true;
}

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, std::shared_ptr<ServerShared> shared, ConnectionLimits::Slot slot)
      : stream_(std::move(socket)),
        timer_(stream_.get_executor()),
        shared_(std::move(shared)),
        slot_(std::move(slot)) {}

  void Start() {
    asio::dispatch(stream_.get_executor(),
                   beast::bind_front_handler(&Session::ReadHeader, shared_from_this()));
  }

 private:
  class Sink;
  std::shared_ptr<EventSink> MakeSink();  // defined after Sink
  const ServerConfig& config() const { return shared_->config; }

  enum class Reading { kNone, kHeader, kBody };
  enum class Timeout { kNone, kDeadline, kShed };  // why the session cancelled a read

  std::chrono::milliseconds BusyIdle() const {
    return std::chrono::milliseconds(config().busy_idle_timeout_ms);
  }
  // Time given to the client to take a response (a slow reader must not hold the connection).
  std::chrono::milliseconds WriteTimeout() const {
    return std::chrono::milliseconds(std::max(30'000, config().read_timeout_ms));
  }

  void StartReadTimer(Reading what, int timeout_ms) {
    reading_ = what;
    timed_out_ = Timeout::kNone;
    read_start_ = Clock::now();
    read_deadline_ = read_start_ + std::chrono::milliseconds(timeout_ms);
    stream_.expires_never();  // the session's timer keeps the read deadline
    ++timer_gen_;
    ArmTimer();
  }

  // Wakes at the deadline; while waiting for a header, also every BusyIdle() to check whether
  // the server is near its connection limit.
  void ArmTimer() {
    Clock::time_point wake = read_deadline_;
    if (reading_ == Reading::kHeader) wake = std::min(wake, Clock::now() + BusyIdle());
    timer_.expires_at(wake);
    timer_.async_wait([self = shared_from_this(), gen = timer_gen_](beast::error_code ec) {
      self->OnTimer(ec, gen);
    });
  }

  void OnTimer(beast::error_code ec, std::uint64_t gen) {
    if (ec || gen != timer_gen_ || reading_ == Reading::kNone) return;
    Clock::time_point now = Clock::now();
    if (now >= read_deadline_) {
      timed_out_ = Timeout::kDeadline;
    } else if (reading_ == Reading::kHeader && now - read_start_ >= BusyIdle() &&
               slot_.ReleaseIfNearLimit()) {
      timed_out_ = Timeout::kShed;  // its place is already free
    } else {
      return ArmTimer();
    }
    beast::error_code ignored;
    stream_.socket().cancel(ignored);  // the pending read completes with operation_aborted
  }

  // The read completed (or failed); returns why the session cancelled it, if it did.
  Timeout EndRead() {
    reading_ = Reading::kNone;
    ++timer_gen_;
    timer_.cancel();
    return timed_out_;
  }

  HttpResponse RequestTimeout(const char* what, int timeout_ms, const char* flag) const {
    return Problem(408, "request-timeout",
                   std::string("the request ") + what + " did not arrive within " +
                       std::to_string(timeout_ms) + " ms (" + flag + ")");
  }

  void ReadHeader() {
    if (shared_->stopping.load()) return Close();
    parser_.emplace();
    parser_->header_limit(kHeaderLimit);
    parser_->body_limit(static_cast<std::uint64_t>(config().max_body_bytes));
    method_.clear();
    match_ = RouteMatch{};
    head_ = false;
    body_unread_ = false;
    request_id_.clear();
    StartReadTimer(Reading::kHeader, config().header_timeout_ms);
    http::async_read_header(stream_, buffer_, *parser_,
                            beast::bind_front_handler(&Session::OnHeader, shared_from_this()));
  }

  void OnHeader(beast::error_code ec, std::size_t) {
    Timeout timed_out = EndRead();
    // Shed (its place already given back), even if the header completed meanwhile.
    if (timed_out == Timeout::kShed) return Close();
    if (ec == asio::error::operation_aborted && timed_out == Timeout::kDeadline &&
        buffer_.size() > 0) {
      // Part of a header, then nothing until the deadline: say so. (An idle keep-alive
      // connection, or one shed because the server is near its limit, is simply closed.)
      start_ = read_start_;
      keep_alive_ = false;
      body_unread_ = true;
      return Send(RequestTimeout("header", config().header_timeout_ms, "--header-timeout-ms"));
    }
    if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
        ec == asio::error::operation_aborted || ec == asio::error::connection_reset ||
        ec == asio::error::eof) {
      return Close();
    }
    start_ = Clock::now();
    if (ec == http::error::body_limit) {
      // The parser checks Content-Length against the limit as soon as the header is complete.
      body_unread_ = true;
      keep_alive_ = false;
      NoteHeader();
      return Send(TooLarge());
    }
    if (ec) {
      // Garbage or an oversized header: answer once, then drop the connection.
      keep_alive_ = false;
      body_unread_ = true;
      return Send(Problem(400, "bad-request", "malformed HTTP request: " + ec.message()));
    }
    NoteHeader();
    auto& req = parser_->get();
    keep_alive_ = req.keep_alive();
    if (req.version() >= 11 && req.count(http::field::host) != 1) {
      keep_alive_ = false;  // RFC 9112 3.2: a 400, and the message cannot be trusted further
      body_unread_ = !parser_->is_done();
      return Send(Problem(400, "bad-request", "an HTTP/1.1 request needs exactly one Host header",
                          {{"/headers/Host", "required, exactly once"}}));
    }
    if (!parser_->is_done() && beast::iequals(req[http::field::expect], "100-continue")) {
      auto cont = std::make_shared<http::response<http::empty_body>>(http::status::continue_,
                                                                     req.version());
      stream_.expires_after(WriteTimeout());
      return http::async_write(
          stream_, *cont, [self = shared_from_this(), cont](beast::error_code wec, std::size_t) {
            if (wec) return self->Close();
            self->ReadBody();
          });
    }
    ReadBody();
  }

  // Method, route and request id of the parsed header, for the answer, the log and metrics.
  void NoteHeader() {
    auto& req = parser_->get();
    method_ = std::string(req.method_string());
    head_ = method_ == "HEAD";
    std::string_view path, query;
    SplitTarget(req.target(), &path, &query);
    match_ = Route(method_, path);
    auto rid = req.find("X-Request-Id");
    if (rid != req.end() && IsSafeRequestId(rid->value())) request_id_ = std::string(rid->value());
  }

  HttpResponse TooLarge() const {
    return Problem(413, "body-too-large",
                   "the body exceeds " + std::to_string(config().max_body_bytes) + " bytes");
  }

  void ReadBody() {
    if (parser_->is_done()) return Dispatch();
    StartReadTimer(Reading::kBody, config().read_timeout_ms);
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&Session::OnBody, shared_from_this()));
  }

  void OnBody(beast::error_code ec, std::size_t) {
    Timeout timed_out = EndRead();
    if (ec == http::error::body_limit) {
      body_unread_ = true;
      keep_alive_ = false;
      return Send(TooLarge());
    }
    if (ec == asio::error::operation_aborted && timed_out == Timeout::kDeadline) {
      // Fewer bytes than Content-Length (or an unfinished chunked body) by the deadline.
      body_unread_ = true;
      keep_alive_ = false;
      return Send(RequestTimeout("body", config().read_timeout_ms, "--read-timeout-ms"));
    }
    if (ec == beast::error::timeout || ec == http::error::end_of_stream ||
        ec == http::error::partial_message || ec == asio::error::connection_reset ||
        ec == asio::error::eof || ec == asio::error::operation_aborted) {
      return Close();
    }
    if (ec) {
      body_unread_ = true;
      keep_alive_ = false;
      return Send(Problem(400, "bad-request", "malformed HTTP body: " + ec.message()));
    }
    Dispatch();
  }

  void Dispatch() {
    if (match_.id == RouteId::kNone) return Send(RoutingProblem());
    auto request = std::make_shared<HttpRequest>();
    auto msg = parser_->release();
    request->method = method_;
    std::string_view path, query;
    SplitTarget(msg.target(), &path, &query);
    request->path = std::string(path);
    request->query = std::string(query);
    for (const auto& field : msg) {
      request->headers.emplace_back(std::string(field.name_string()), std::string(field.value()));
    }
    request->body = std::move(msg.body());
    request->request_id = request_id_;
    parser_.reset();

    shared_->active_requests.fetch_add(1);
    in_flight_ = true;
    Reply reply = [self = shared_from_this()](HttpResponse res) {
      asio::post(self->stream_.get_executor(),
                 [self, res = std::move(res)]() mutable { self->Send(std::move(res)); });
    };
    const HandlerContext* ctx = &shared_->ctx;
    RouteMatch match = match_;
    auto handle = [ctx, request, match, reply = std::move(reply)]() mutable {
      try {
        HandleRoute(*ctx, *request, match, reply);  // a copy: `reply` stays usable below
      } catch (const std::exception& e) {
        // Handlers report errors as values; this is the edge where a stray exception becomes
        // a 500 instead of taking the server down.
        reply(Problem(500, "internal", e.what()));
      }
    };
    // Reading one job runs here, saving two thread hand-offs on the busiest route, when the
    // store says such a read never waits (a local WAL or memory store; a network store says
    // no) or a finished job's document is cached and no key needs checking (HandleGetJob
    // answers from the cache; with keys, Authorize reads the key and the job's owner from the
    // store first). Every other store call (writes may wait for a group
    // commit) runs on the store pool.
    const bool cheap = match.id == RouteId::kHealthz ||
                       (match.id == RouteId::kGetJob &&
                        (ctx->store->ReadsAreCheap() ||
                         (!ctx->keys && ctx->job_cache && ctx->job_cache->Contains(match.job_id))));
    if (cheap) return handle();
    shared_->ctx.pool->Post(std::move(handle));
  }

  HttpResponse RoutingProblem() const {
    switch (match_.error_status) {
      case 400:
        return Problem(400, "bad-request", "the path has a malformed percent-escape",
                       {{"/path", "every % must be followed by two hex digits"}});
      case 405: {
        HttpResponse res = Problem(405, "method-not-allowed",
                                   Echo(method_) + " is not allowed here; use " + match_.allow);
        res.SetHeader("Allow", match_.allow);
        return res;
      }
      case 501:
        return Problem(501, "not-implemented",
                       "the method '" + Echo(method_) +
                           "' is not implemented; this server serves " + ServedMethods());
      default: return Problem(404, "not-found", "no such resource");
    }
  }

  // Logs and counts the request; the response status is final here.
  void Finish(int status) {
    double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    shared_->ctx.metrics->RecordRequest(match_.label_route, method_, status, seconds);
    if (config().access_log) {
      LogJson("info", {{"request_id", request_id_},
                       {"method", method_},
                       {"route", RouteTemplate(match_.label_route)},
                       {"status", status},
                       {"ms", std::round(seconds * 1e4) / 10}});
    }
    if (in_flight_) {
      in_flight_ = false;
      shared_->active_requests.fetch_sub(1);
    }
  }

  void Send(HttpResponse res) {
    if (request_id_.empty()) request_id_ = NewRequestId(*shared_->ctx.env);
    if (shared_->stopping.load()) keep_alive_ = false;
    if (res.stream && !head_) return SendStreamHead(std::move(res));
    Finish(res.status);

    auto msg = std::make_shared<http::response<http::string_body>>(
        static_cast<http::status>(res.status), 11);
    msg->set(http::field::server, "jampacker");
    msg->set("X-Request-Id", request_id_);
    for (auto& [name, value] : res.headers) msg->insert(name, value);
    if (!res.content_type.empty()) msg->set(http::field::content_type, res.content_type);
    msg->body() = std::move(res.body);
    msg->keep_alive(keep_alive_);
    if (res.stream) {
      msg->chunked(true);  // HEAD of an event stream: the GET's framing, and no stream
    } else if (res.status != 204 && res.status != 304) {
      msg->prepare_payload();  // for HEAD too: Content-Length of the body a GET would get
    }
    stream_.expires_after(WriteTimeout());
    if (head_) {
      auto serializer = std::make_shared<http::response_serializer<http::string_body>>(*msg);
      return http::async_write_header(
          stream_, *serializer,
          [self = shared_from_this(), msg, serializer](beast::error_code ec, std::size_t) {
            self->OnWrite(ec);
          });
    }
    http::async_write(
        stream_, *msg,
        [self = shared_from_this(), msg](beast::error_code ec, std::size_t) { self->OnWrite(ec); });
  }

  void OnWrite(beast::error_code ec) {
    if (ec) return Close();
    if (body_unread_) return Linger();
    if (!keep_alive_) return Close();
    ReadHeader();
  }

  void SendStreamHead(HttpResponse res) {
    auto head = std::make_shared<http::response<http::empty_body>>(
        static_cast<http::status>(res.status), 11);
    head->set(http::field::server, "jampacker");
    head->set("X-Request-Id", request_id_);
    for (auto& [name, value] : res.headers) head->insert(name, value);
    head->set(http::field::content_type, res.content_type);
    head->keep_alive(keep_alive_);
    head->chunked(true);
    auto serializer = std::make_shared<http::response_serializer<http::empty_body>>(*head);
    stream_.expires_after(StreamWriteTimeout());
    http::async_write_header(stream_, *serializer,
                             [self = shared_from_this(), head, serializer,
                              start = std::move(res.stream)](beast::error_code ec, std::size_t) {
                               if (ec) return self->EndStream(false);
                               start(self->MakeSink());
                             });
  }

  std::chrono::milliseconds StreamWriteTimeout() const {
    return std::chrono::milliseconds(std::max(30'000, 2 * config().sse_heartbeat_ms));
  }

  void WriteChunk(std::shared_ptr<std::string> data, std::function<void(bool)> done) {
    if (stream_ended_) return done(false);
    stream_.expires_after(StreamWriteTimeout());
    asio::async_write(stream_, http::make_chunk(asio::buffer(*data)),
                      [self = shared_from_this(), data, done = std::move(done)](
                          beast::error_code ec, std::size_t) {
                        if (ec) self->EndStream(false);
                        done(!ec);
                      });
  }

  void EndStream(bool ok) {
    if (stream_ended_) return;
    stream_ended_ = true;
    Finish(200);
    if (!ok) return Close();
    stream_.expires_after(StreamWriteTimeout());
    asio::async_write(stream_, http::make_chunk_last(),
                      [self = shared_from_this()](beast::error_code ec, std::size_t) {
                        self->stream_ended_ = false;
                        self->OnWrite(ec);
                      });
  }

  void Linger() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    drain_.resize(16 * 1024);
    drained_ = 0;
    stream_.expires_after(kLingerTime);
    Drain();
  }

  void Drain() {
    stream_.async_read_some(asio::buffer(drain_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              self->drained_ += n;
                              if (ec || self->drained_ > kLingerMaxBytes) return self->Close();
                              self->Drain();
                            });
  }

  void Close() {
    if (in_flight_) Finish(499);
    EndRead();
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.close();
    // The connection's place is free at once, even while a handler still holds the session.
    slot_ = ConnectionLimits::Slot();
  }

  beast::tcp_stream stream_;
  asio::steady_timer timer_;  // read deadlines and busy-server shedding (see ArmTimer)
  beast::flat_buffer buffer_;
  std::shared_ptr<ServerShared> shared_;
  ConnectionLimits::Slot slot_;  // after shared_, which owns the limits it points into
  std::optional<http::request_parser<http::string_body>> parser_;
  std::vector<char> drain_;
  std::size_t drained_ = 0;

  // The read in progress.
  Reading reading_ = Reading::kNone;
  Timeout timed_out_ = Timeout::kNone;
  Clock::time_point read_start_, read_deadline_;
  std::uint64_t timer_gen_ = 0;  // tells a stale timer wake-up from the current one

  // The request being served.
  Clock::time_point start_;
  std::string method_;
  RouteMatch match_;
  std::string request_id_;
  bool head_ = false;  // a HEAD request: the answer's header only
  bool keep_alive_ = true;
  bool body_unread_ = false;  // the connection holds unread body bytes: linger, then close
  bool in_flight_ = false;    // counted in active_requests
  bool stream_ended_ = false;
};

// The event-stream side of a session; hops onto the session's strand for every write.
class Session::Sink : public EventSink {
 public:
  explicit Sink(std::shared_ptr<Session> session) : session_(std::move(session)) {}
  void Write(std::string chunk, std::function<void(bool)> done) override {
    auto data = std::make_shared<std::string>(std::move(chunk));
    asio::post(session_->stream_.get_executor(),
               [s = session_, data, done = std::move(done)]() mutable {
                 s->WriteChunk(data, std::move(done));
               });
  }
  void End() override {
    asio::post(session_->stream_.get_executor(), [s = session_] { s->EndStream(true); });
  }

 private:
  std::shared_ptr<Session> session_;
};

std::shared_ptr<EventSink> Session::MakeSink() {
  return std::make_shared<Sink>(shared_from_this());
}

}  // namespace

std::string NewRequestId(Env& env) { return RandomHex(env, 8); }

void StartHttpSession(tcp::socket socket, std::shared_ptr<ServerShared> shared,
                      ConnectionLimits::Slot slot) {
  beast::error_code ignored;
  socket.set_option(tcp::no_delay(true), ignored);
  std::make_shared<Session>(std::move(socket), std::move(shared), std::move(slot))->Start();
}

}  // namespace jp::service
