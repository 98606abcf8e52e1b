// One HTTP/1.1 connection (internal to the server: included only by the listener and the
// session). Reads a request with size and time limits, routes it, runs the handler on the store
// pool and writes the answer back on the connection's strand; keeps the connection alive.
// Read deadlines are kept by a timer of the session's own (not the stream's), so that a
// connection that timed out can still be told so (408), and an idle one can be shed early when
// the server is near its connection limit.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include <boost/asio/ip/tcp.hpp>

#include "service/http/connection_limits.h"
#include "service/http/handlers_context.h"
#include "service/http/metrics.h"
#include "service/http/server_config.h"

namespace jp::service {

// State shared by the listener, every session and the server.
struct ServerShared {
  ServerConfig config;
  HandlerContext ctx;  // points into the server (store, pool, metrics, config)
  std::shared_ptr<ConnectionLimits> limits;  // open connections; set by the listener
  std::atomic<int> active_requests{0};  // dispatched and not yet answered (drained at shutdown)
  std::atomic<bool> stopping{false};
};

// `slot` is the connection's admission by shared->limits; the session gives it back on close.
void StartHttpSession(boost::asio::ip::tcp::socket socket, std::shared_ptr<ServerShared> shared,
                      ConnectionLimits::Slot slot);

// A fresh X-Request-Id: 16 hex digits (64 bits from env's secure random source).
std::string NewRequestId(Env& env = RealEnv());

}  // namespace jp::service
