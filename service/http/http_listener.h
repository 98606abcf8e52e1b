// Accepts connections and starts a session for each. A connection beyond --max-connections or
// --max-connections-per-client (see ConnectionLimits) gets a canned 503 problem with Retry-After,
// written without waiting, and is closed at once. Internal to the server.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include "core/model/status.h"
#include "service/http/connection_limits.h"
#include "service/http/http_session.h"

namespace jp::service {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Creates shared->limits from shared->config.
  Listener(boost::asio::io_context& ioc, std::shared_ptr<ServerShared> shared);
  ~Listener();

  Status Open(const boost::asio::ip::tcp::endpoint& endpoint);  // bind + listen
  int port() const { return port_; }
  void Run();    // start accepting
  void Close();  // stop accepting (posts to the listener's executor)

 private:
  void Accept();
  void OnAccepted(boost::asio::ip::tcp::socket socket);
  void OnAcceptError(const boost::system::error_code& ec);
  void Refuse(boost::asio::ip::tcp::socket& socket, ConnectionLimits::Admit why);
  void NoteRefused();

  boost::asio::io_context& ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer backoff_;
  std::shared_ptr<ServerShared> shared_;
  int port_ = 0;
  // Kept open so that, out of file descriptors, one can be freed to accept and refuse the
  // waiting connection rather than leave it (and the listener) stuck.
  int spare_fd_ = -1;
  // Canned answers (bodies) to refused connections.
  std::string server_full_body_, client_full_body_;
  // Refusals and accept errors are logged at most every 10 s (refusals with their count).
  long refused_ = 0;
  std::chrono::steady_clock::time_point last_refusal_log_{}, last_accept_error_log_{};
};

}  // namespace jp::service
