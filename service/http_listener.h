// Accepts connections and starts a session for each, refusing (closing) those beyond
// --max-connections. Internal to the server.
#pragma once

#include <memory>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include "core/status.h"
#include "service/http_session.h"

namespace jp::service {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(boost::asio::io_context& ioc, std::shared_ptr<ServerShared> shared);

  Status Open(const boost::asio::ip::tcp::endpoint& endpoint);  // bind + listen
  int port() const { return port_; }
  void Run();    // start accepting
  void Close();  // stop accepting (posts to the listener's executor)

 private:
  void Accept();

  boost::asio::io_context& ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer backoff_;
  std::shared_ptr<ServerShared> shared_;
  int port_ = 0;
};

}  // namespace jp::service
