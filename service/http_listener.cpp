#include "service/http_listener.h"

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <nlohmann/json.hpp>

#include "service/log.h"

namespace jp::service {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

Listener::Listener(asio::io_context& ioc, std::shared_ptr<ServerShared> shared)
    : ioc_(ioc), acceptor_(asio::make_strand(ioc)), backoff_(acceptor_.get_executor()),
      shared_(std::move(shared)) {}

Status Listener::Open(const tcp::endpoint& endpoint) {
  boost::system::error_code ec;
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    return Status::Unavailable("cannot listen on " + endpoint.address().to_string() + ":" +
                               std::to_string(endpoint.port()) + ": " + ec.message());
  }
  port_ = acceptor_.local_endpoint().port();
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
        if (ec) {
          // E.g. out of file descriptors: back off instead of spinning on accept.
          LogJson("warn", {{"msg", "accept failed"}, {"error", ec.message()}});
          self->backoff_.expires_after(std::chrono::milliseconds(50));
          self->backoff_.async_wait([self](boost::system::error_code wec) {
            if (!wec) self->Accept();
          });
          return;
        }
        if (self->shared_->connections.load() >= self->shared_->config.max_connections) {
          boost::system::error_code ignored;
          socket.close(ignored);  // over --max-connections: refuse
        } else {
          StartHttpSession(std::move(socket), self->shared_);
        }
        self->Accept();
      });
}

}  // namespace jp::service
