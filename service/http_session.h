// One HTTP/1.1 connection (internal to the server: included only by the listener and the
// session). Reads a request with size and time limits, routes it, runs the handler on the store
// pool and writes the answer back on the connection's strand; keeps the connection alive.
#pragma once

#include <atomic>
#include <memory>

#include <boost/asio/ip/tcp.hpp>

#include "service/handlers_context.h"
#include "service/metrics.h"
#include "service/server_config.h"

namespace jp::service {

// State shared by the listener, every session and the server.
struct ServerShared {
  ServerConfig config;
  HandlerContext ctx;                  // points into the server (store, pool, metrics, config)
  std::atomic<int> connections{0};     // open sessions
  std::atomic<int> active_requests{0}; // dispatched and not yet answered (drained at shutdown)
  std::atomic<bool> stopping{false};
};

void StartHttpSession(boost::asio::ip::tcp::socket socket, std::shared_ptr<ServerShared> shared);

}  // namespace jp::service
