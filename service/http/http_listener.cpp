#include "service/http/http_listener.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <nlohmann/json.hpp>

#include "service/common/log.h"
#include "service/http/problem.h"

namespace jp::service {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

// One key per client address; an IPv4 client seen through a dual-stack socket counts as itself.
std::string ClientKey(const asio::ip::address& address) {
  if (address.is_v6() && address.to_v6().is_v4_mapped()) {
    return asio::ip::make_address_v4(asio::ip::v4_mapped, address.to_v6()).to_string();
  }
  return address.to_string();
}

int OpenSpareFd() { return ::open("/dev/null", O_RDONLY | O_CLOEXEC); }

}  // namespace

Listener::Listener(asio::io_context& ioc, std::shared_ptr<ServerShared> shared)
    : ioc_(ioc),
      acceptor_(asio::make_strand(ioc)),
      backoff_(acceptor_.get_executor()),
      shared_(std::move(shared)) {
  const ServerConfig& c = shared_->config;
  shared_->limits =
      std::make_shared<ConnectionLimits>(c.max_connections, c.max_connections_per_client);
  server_full_body_ = Problem(503, "too-many-connections",
                              "the server has its most connections open (--max-connections " +
                                  std::to_string(c.max_connections) + "); retry later")
                          .body;
  client_full_body_ =
      Problem(503, "too-many-connections",
              "this client address has its most connections open (--max-connections-per-client " +
                  std::to_string(c.max_connections_per_client) + "); reuse one, or retry later")
          .body;
}

Listener::~Listener() {
  if (spare_fd_ >= 0) ::close(spare_fd_);
}

Status Listener::Open(const tcp::endpoint& endpoint) {
  boost::system::error_code ec;
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  // Synchronous accepts (see OnAcceptError) must never block the listener's strand.
  if (!ec) acceptor_.non_blocking(true, ec);
  if (ec) {
    return Status::Unavailable("cannot listen on " + endpoint.address().to_string() + ":" +
                               std::to_string(endpoint.port()) + ": " + ec.message());
  }
  port_ = acceptor_.local_endpoint().port();
  spare_fd_ = OpenSpareFd();
  return Status::Ok();
}

void Listener::Run() {
  asio::post(acceptor_.get_executor(), [self = shared_from_this()] { self->Accept(); });
}

void Listener::Close() {
  asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
    boost::system::error_code ignored;
    self->backoff_.cancel();
    self->acceptor_.close(ignored);
  });
}

void Listener::Accept() {
  // Each connection gets its own strand, so its handlers never run concurrently.
  acceptor_.async_accept(
      asio::make_strand(ioc_),
      [self = shared_from_this()](boost::system::error_code ec, tcp::socket socket) {
        if (!self->acceptor_.is_open() || ec == asio::error::operation_aborted) return;
        if (ec) return self->OnAcceptError(ec);
        self->OnAccepted(std::move(socket));
        self->Accept();
      });
}

void Listener::OnAccepted(tcp::socket socket) {
  boost::system::error_code ec;
  tcp::endpoint peer = socket.remote_endpoint(ec);
  if (ec) return;  // the client is already gone; the socket closes here
  ConnectionLimits::Slot slot;
  ConnectionLimits::Admit admit = shared_->limits->TryAdmit(ClientKey(peer.address()), &slot);
  if (admit != ConnectionLimits::Admit::kOk) return Refuse(socket, admit);
  StartHttpSession(std::move(socket), shared_, std::move(slot));
}

void Listener::OnAcceptError(const boost::system::error_code& ec) {
  bool out_of_fds = ec == asio::error::no_descriptors || ec.value() == ENFILE;
  bool refused_one = false;
  if (out_of_fds && spare_fd_ >= 0) {
    // Free the spare descriptor, take the waiting connection, refuse it, take the spare back:
    // the client gets an answer, and the backlog does not fill with connections nobody takes.
    ::close(spare_fd_);
    tcp::socket socket(ioc_);
    boost::system::error_code aec;
    acceptor_.accept(socket, aec);
    if (!aec) {
      Refuse(socket, ConnectionLimits::Admit::kServerFull);
      refused_one = true;
    }
    spare_fd_ = OpenSpareFd();
  }
  if (refused_one) return Accept();  // more may be waiting
  auto now = std::chrono::steady_clock::now();
  if (now - last_accept_error_log_ >= std::chrono::seconds(10)) {
    LogJson("warn", {{"msg", "accept failed"}, {"error", ec.message()}});
    last_accept_error_log_ = now;
  }
  // E.g. out of file descriptors and nobody waiting: back off instead of spinning on accept.
  backoff_.expires_after(std::chrono::milliseconds(50));
  backoff_.async_wait([self = shared_from_this()](boost::system::error_code wec) {
    if (!wec) self->Accept();
  });
}

void Listener::Refuse(tcp::socket& socket, ConnectionLimits::Admit why) {
  const std::string& body =
      why == ConnectionLimits::Admit::kClientFull ? client_full_body_ : server_full_body_;
  std::string response =
      "HTTP/1.1 503 Service Unavailable\r\nServer: jampacker\r\nX-Request-Id: " + NewRequestId() +
      "\r\nContent-Type: application/problem+json\r\nRetry-After: 1\r\nConnection: close\r\n"
      "Content-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  boost::system::error_code ec;
  // Never wait on the peer: non-blocking, best effort (a full send buffer loses the answer).
  socket.non_blocking(true, ec);
  // Take what the client already sent, so that closing does not reset the connection (and
  // discard the answer) because of unread bytes.
  char discard[4096];
  socket.read_some(asio::buffer(discard), ec);
  socket.write_some(asio::buffer(response), ec);
  socket.shutdown(tcp::socket::shutdown_both, ec);
  socket.close(ec);
  NoteRefused();
}

void Listener::NoteRefused() {
  ++refused_;
  auto now = std::chrono::steady_clock::now();
  if (now - last_refusal_log_ < std::chrono::seconds(10)) return;
  LogJson(
      "warn",
      {{"msg", "connections refused"}, {"count", refused_}, {"open", shared_->limits->total()}});
  refused_ = 0;
  last_refusal_log_ = now;
}

}  // namespace jp::service
