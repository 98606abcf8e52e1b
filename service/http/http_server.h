// The HTTP front door: I/O threads, the store pool, the listener, metrics. Plain interface; the
// Beast/Asio machinery stays in the .cpp files.
#pragma once

#include <chrono>
#include <memory>

#include "core/model/status.h"
#include "service/http/server_config.h"
#include "service/store/cell_store.h"
#include "service/store/job_store.h"
#include "service/store/key_store.h"
#include "service/store/session_store.h"

namespace jp::service {

class WorkerMonitor;

class HttpServer {
 public:
  // `store` and `workers` must outlive the server; `workers` may be null (tests of the HTTP layer
  // alone; /readyz then answers 503).
  HttpServer(const ServerConfig& config, JobStore& store, WorkerMonitor* workers,
             Env& env = RealEnv());
  // The same with the store of live-cell sessions (the form above keeps them in memory);
  // `sessions` must outlive the server.
  HttpServer(const ServerConfig& config, JobStore& store, SessionStore& sessions,
             WorkerMonitor* workers, Env& env = RealEnv());
  ~HttpServer();  // Stop(0) if running
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // The store of robot cells and live observations (by default one in memory); call before
  // Start. `cells` must outlive the server.
  void UseCells(CellStore& cells);
  // Requires API keys from now on (serve --require-keys; auth.h), rate-limited per key by
  // config.rate_limit_rps/burst; call before Start. `keys` must outlive the server.
  void UseKeys(KeyStore& keys);

  // Binds config.host:config.port and starts serving on config.io_threads threads.
  Status Start();
  int port() const;  // the bound port (the actual one when config.port was 0)

  // Blocks until SIGTERM or SIGINT arrives.
  void WaitForSignal();
  // Stops accepting, lets in-flight requests finish within `grace` (event streams and
  // Prefer: wait end early), then closes every connection and joins the threads. Idempotent.
  void Stop(std::chrono::milliseconds grace);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jp::service
