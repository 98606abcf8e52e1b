#include "service/callback/callback_deliverer.h"

#include <optional>
#include <set>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>

#include <nlohmann/json.hpp>

#include "api/callback_url.h"
#include "service/callback/callback_signature.h"
#include "service/common/ip_classify.h"
#include "service/common/log.h"
#include "service/http/http_job_json.h"

namespace jp::service {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

constexpr std::size_t kMaxResponseBodyBytes =
    64 * 1024;  // read and dropped: only the status counts

// The Host header: the URL's host (an IPv6 literal in brackets), with its port unless default.
std::string HostHeader(const api::CallbackUrl& url) {
  std::string host =
      url.ip_literal && url.host.find(':') != std::string::npos ? "[" + url.host + "]" : url.host;
  if (url.port != (url.https ? 443 : 80)) host += ":" + std::to_string(url.port);
  return host;
}

// One request/response exchange on a connected (and, for https, handshaken) stream.
struct Exchange {
  http::request<http::string_body> request;
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  const char* stage = "connect";
  beast::error_code error;

  template <typename Stream>
  void Run(Stream& stream) {
    stage = "send the request";
    http::async_write(stream, request, [this, &stream](beast::error_code ec, std::size_t) {
      if (ec) {
        error = ec;
        return;
      }
      stage = "read the response";
      http::async_read(stream, buffer, parser,
                       [this](beast::error_code read_ec, std::size_t) { error = read_ec; });
    });
  }
};

}  // namespace

// The HTTP client: one io_context per attempt (run on the delivering thread, so an attempt's
// timeout is the tcp_stream's), registered here so that Stop can cut them short.
class CallbackDeliverer::Attempts {
 public:
  Attempts() : tls_(asio::ssl::context::tls_client) {
    tls_.set_default_verify_paths();
    tls_.set_verify_mode(asio::ssl::verify_peer);
    SSL_CTX_set_min_proto_version(tls_.native_handle(), TLS1_2_VERSION);
  }

  void CancelAll() {
    std::lock_guard<std::mutex> lock(mu_);
    canceled_ = true;
    for (asio::io_context* ioc : running_) ioc->stop();
  }

  CallbackOutcome Post(const api::CallbackUrl& url, const std::vector<std::string>& addresses,
                       const std::string& body, const std::string& signature,
                       std::chrono::milliseconds timeout) {
    std::vector<tcp::endpoint> endpoints;
    for (const std::string& text : addresses) {
      beast::error_code ec;
      asio::ip::address address = asio::ip::make_address(text, ec);
      if (!ec) endpoints.emplace_back(address, url.port);
    }
    if (endpoints.empty()) return {0, "no address to connect to", false};

    Exchange x;
    x.request = {http::verb::post, url.target, 11};
    x.request.set(http::field::host, HostHeader(url));
    x.request.set(http::field::user_agent, "jampacker-callbacks");
    x.request.set(http::field::content_type, "application/json");
    x.request.set("Jampacker-Signature", signature);
    x.request.keep_alive(false);
    x.request.body() = body;
    x.request.prepare_payload();
    x.parser.body_limit(kMaxResponseBodyBytes);

    asio::io_context ioc;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (canceled_) return {0, "", true};
      running_.insert(&ioc);
    }
    if (url.https) {
      beast::ssl_stream<beast::tcp_stream> stream(ioc, tls_);
      // SNI and the certificate's name check: for the URL's host, not the address connected to.
      if (!url.ip_literal) SSL_set_tlsext_host_name(stream.native_handle(), url.host.c_str());
      stream.set_verify_callback(asio::ssl::host_name_verification(url.host));
      beast::get_lowest_layer(stream).expires_after(timeout);
      beast::get_lowest_layer(stream).async_connect(
          endpoints, [&](beast::error_code ec, const tcp::endpoint&) {
            if (ec) {
              x.error = ec;
              return;
            }
            x.stage = "TLS handshake";
            stream.async_handshake(asio::ssl::stream_base::client, [&](beast::error_code hs) {
              if (hs) {
                x.error = hs;
                return;
              }
              x.Run(stream);
            });
          });
      ioc.run();
    } else {
      beast::tcp_stream stream(ioc);
      stream.expires_after(timeout);
      stream.async_connect(endpoints, [&](beast::error_code ec, const tcp::endpoint&) {
        if (ec) {
          x.error = ec;
          return;
        }
        x.Run(stream);
      });
      ioc.run();
    }
    bool canceled = false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      running_.erase(&ioc);
      canceled = canceled_;
    }
    // A status line is an answer, even if the body was cut short or too long to keep.
    if (x.parser.is_header_done())
      return {static_cast<int>(x.parser.get().result_int()), "", false};
    if (canceled) return {0, "", true};
    std::string why = x.error == beast::error::timeout
                          ? "timed out after " + std::to_string(timeout.count()) + " ms"
                          : x.error.message();
    return {0, std::string("could not ") + x.stage + ": " + why, false};
  }

 private:
  std::mutex mu_;
  std::set<asio::io_context*> running_;
  bool canceled_ = false;
  asio::ssl::context tls_;
};

std::string CallbackEventPayload(int attempt, const CallbackOutcome& outcome, bool delivered,
                                 std::optional<std::int64_t> next_attempt_ms) {
  nlohmann::json p = {{"attempt", attempt},
                      {"status", nullptr},
                      {"delivered", delivered},
                      {"next_retry_at", nullptr}};
  if (outcome.status != 0) p["status"] = outcome.status;
  else p["error"] = outcome.error;
  if (next_attempt_ms) p["next_retry_at"] = FormatTimestampMs(*next_attempt_ms);
  return p.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

CallbackDeliverer::CallbackDeliverer(JobStore& store, CallbackOptions options, Env& env)
    : store_(store),
      options_(std::move(options)),
      env_(env),
      name_prefix_("cb" + RandomHex(env, 6) + "-"),
      attempts_(std::make_unique<Attempts>()) {}

CallbackDeliverer::~CallbackDeliverer() { Stop(); }

void CallbackDeliverer::Start() {
  std::lock_guard<std::mutex> lock(mu_);
  if (started_) return;
  started_ = true;
  for (int i = 0; i < std::max(1, options_.threads); ++i)
    threads_.emplace_back([this, i] { Run(i); });
}

void CallbackDeliverer::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  wake_.notify_all();
  attempts_->CancelAll();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void CallbackDeliverer::Run(int index) {
  const std::string name = name_prefix_ + std::to_string(index);
  // Longer than an attempt can take (resolution, then the whole exchange), so a claim runs out
  // only when its deliverer died.
  const std::int64_t lease_ms = 2 * options_.timeout.count() + 30'000;
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_) {
    lock.unlock();
    Result<std::optional<CallbackDelivery>> claimed =
        store_.ClaimCallback(name, lease_ms, env_.NowMs());
    const bool got = claimed.ok() && claimed->has_value();
    if (got) Deliver(**claimed, name);
    if (!claimed.ok()) {
      LogJson("warn", {{"msg", "cannot claim a callback"}, {"error", claimed.status().message()}});
    }
    lock.lock();
    if (!got) wake_.wait_for(lock, options_.poll_interval, [this] { return stopping_; });
  }
}

void CallbackDeliverer::Deliver(const CallbackDelivery& delivery, const std::string& deliverer) {
  const int attempt = delivery.attempts + 1;
  CallbackOutcome outcome;
  bool permanent = false;  // retrying cannot help
  Result<Job> job = store_.Get(delivery.job_id);
  std::string why;
  std::optional<api::CallbackUrl> url = api::ParseCallbackUrl(delivery.url, &why);
  if (!job.ok()) {
    if (job.status().code() == StatusCode::kNotFound) return;  // deleted: its delivery too
    outcome.error = "cannot read the job: " + job.status().message();
  } else if (!url) {
    outcome.error = "callback_url " + why;  // validated at POST: only a changed rule gets here
    permanent = true;
  } else {
    Result<std::vector<std::string>> addresses =
        ResolveCallbackHost(url->host, options_.allow_private);
    if (!addresses.ok()) {
      outcome.error = addresses.status().message();
    } else {
      const std::string body = JobJsonText(*job, true);
      const std::string signature = CallbackSignature(options_.secret, env_.NowMs() / 1000, body);
      outcome = attempts_->Post(*url, *addresses, body, signature, options_.timeout);
    }
  }
  if (outcome.canceled) return;  // shutting down: the claim runs out and the attempt is made again

  const bool delivered = outcome.status >= 200 && outcome.status < 300;
  const std::int64_t now_ms = env_.NowMs();
  std::optional<std::int64_t> next;
  if (!delivered && !permanent && attempt < kMaxCallbackAttempts) {
    std::uint32_t random = 0;
    env_.RandomBytes(&random, sizeof random);
    next = NextCallbackAttemptMs(options_.retry, attempt, delivery.finished_at_ms, now_ms,
                                 random / 4294967296.0);
  }
  const std::string payload = CallbackEventPayload(attempt, outcome, delivered, next);
  Result<std::int64_t> recorded =
      store_.RecordCallbackAttempt(delivery.job_id, deliverer, payload, next, now_ms);
  nlohmann::json log = {{"msg", "callback attempt"},
                        {"job", delivery.job_id},
                        {"attempt", attempt},
                        {"delivered", delivered}};
  if (outcome.status != 0) log["status"] = outcome.status;
  else log["error"] = outcome.error;
  if (!recorded.ok()) log["record_error"] = recorded.status().message();
  LogJson(delivered ? "info" : "warn", std::move(log));
}

}  // namespace jp::service
