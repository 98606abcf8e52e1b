#include "service/http_session.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "service/handlers_dispatch.h"
#include "service/log.h"
#include "service/problem.h"
#include "service/router.h"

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

std::string NewRequestId() {
  thread_local std::mt19937_64 rng{std::random_device{}()};
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, std::shared_ptr<ServerShared> shared)
      : stream_(std::move(socket)), shared_(std::move(shared)) {
    shared_->connections.fetch_add(1);
  }
  ~Session() { shared_->connections.fetch_sub(1); }

  void Start() {
    asio::dispatch(stream_.get_executor(),
                   beast::bind_front_handler(&Session::ReadHeader, shared_from_this()));
  }

 private:
  class Sink;
  std::shared_ptr<EventSink> MakeSink();  // defined after Sink
  const ServerConfig& config() const { return shared_->config; }

  void ReadHeader() {
    if (shared_->stopping.load()) return Close();
    parser_.emplace();
    parser_->header_limit(kHeaderLimit);
    parser_->body_limit(static_cast<std::uint64_t>(config().max_body_bytes));
    method_.clear();
    match_ = RouteMatch{};
    body_unread_ = false;
    request_id_.clear();
    stream_.expires_after(std::chrono::milliseconds(config().header_timeout_ms));
    http::async_read_header(stream_, buffer_, *parser_,
                            beast::bind_front_handler(&Session::OnHeader, shared_from_this()));
  }

  void OnHeader(beast::error_code ec, std::size_t) {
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
    if (!parser_->is_done() && beast::iequals(req[http::field::expect], "100-continue")) {
      auto cont = std::make_shared<http::response<http::empty_body>>(http::status::continue_,
                                                                     req.version());
      return http::async_write(stream_, *cont,
                               [self = shared_from_this(), cont](beast::error_code wec,
                                                                 std::size_t) {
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
    std::string_view target = req.target();
    match_ = Route(method_, target.substr(0, target.find('?')));
    auto rid = req.find("X-Request-Id");
    if (rid != req.end() && IsSafeRequestId(rid->value())) request_id_ = std::string(rid->value());
  }

  HttpResponse TooLarge() const {
    return Problem(413, "body-too-large",
                   "the body exceeds " + std::to_string(config().max_body_bytes) + " bytes");
  }

  void ReadBody() {
    if (parser_->is_done()) return Dispatch();
    stream_.expires_after(std::chrono::milliseconds(config().read_timeout_ms));
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&Session::OnBody, shared_from_this()));
  }

  void OnBody(beast::error_code ec, std::size_t) {
    if (ec == http::error::body_limit) {
      body_unread_ = true;
      keep_alive_ = false;
      return Send(TooLarge());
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
    if (match_.id == RouteId::kNone) {
      HttpResponse res = match_.error_status == 405
                             ? Problem(405, "method-not-allowed",
                                       method_ + " is not allowed here; use " + match_.allow)
                             : Problem(404, "not-found", "no such resource");
      if (match_.error_status == 405) res.SetHeader("Allow", match_.allow);
      return Send(std::move(res));
    }
    auto request = std::make_shared<HttpRequest>();
    auto msg = parser_->release();
    request->method = method_;
    std::string_view target = msg.target();
    std::size_t q = target.find('?');
    request->path = std::string(target.substr(0, q));
    if (q != std::string_view::npos) request->query = std::string(target.substr(q + 1));
    for (const auto& field : msg) {
      request->headers.emplace_back(std::string(field.name_string()), std::string(field.value()));
    }
    request->body = std::move(msg.body());
    request->request_id = request_id_;
    parser_.reset();

    shared_->active_requests.fetch_add(1);
    in_flight_ = true;
    Reply reply = [self = shared_from_this()](HttpResponse res) {
      asio::post(self->stream_.get_executor(), [self, res = std::move(res)]() mutable {
        self->Send(std::move(res));
      });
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
    // Reading one job is a single-row read on the store's reader connection, which never waits
    // for writers (WAL): it runs here, saving two thread hand-offs on the busiest route. Every
    // other store call (writes may wait for a group commit) runs on the store pool.
    if (match.id == RouteId::kGetJob || match.id == RouteId::kHealthz) return handle();
    shared_->ctx.pool->Post(std::move(handle));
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
    if (request_id_.empty()) request_id_ = NewRequestId();
    if (shared_->stopping.load()) keep_alive_ = false;
    if (res.stream) return SendStreamHead(std::move(res));
    Finish(res.status);

    auto msg = std::make_shared<http::response<http::string_body>>(
        static_cast<http::status>(res.status), 11);
    msg->set(http::field::server, "jampacker");
    msg->set("X-Request-Id", request_id_);
    for (auto& [name, value] : res.headers) msg->insert(name, value);
    if (!res.content_type.empty()) msg->set(http::field::content_type, res.content_type);
    msg->body() = std::move(res.body);
    msg->keep_alive(keep_alive_);
    if (res.status != 204 && res.status != 304) msg->prepare_payload();
    http::async_write(stream_, *msg,
                      [self = shared_from_this(), msg](beast::error_code ec, std::size_t) {
                        self->OnWrite(ec);
                      });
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
    http::async_write_header(
        stream_, *serializer,
        [self = shared_from_this(), head, serializer, start = std::move(res.stream)](
            beast::error_code ec, std::size_t) {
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
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.close();
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::shared_ptr<ServerShared> shared_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::vector<char> drain_;
  std::size_t drained_ = 0;

  // The request being served.
  Clock::time_point start_;
  std::string method_;
  RouteMatch match_;
  std::string request_id_;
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

void StartHttpSession(tcp::socket socket, std::shared_ptr<ServerShared> shared) {
  beast::error_code ignored;
  socket.set_option(tcp::no_delay(true), ignored);
  std::make_shared<Session>(std::move(socket), std::move(shared))->Start();
}

}  // namespace jp::service
