#include "service/http/http_server.h"

#include <csignal>
#include <future>
#include <optional>
#include <thread>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "service/common/log.h"

#include "service/http/handlers_sessions.h"
#include "service/http/http_listener.h"
#include "service/http/http_session.h"
#include "service/http/http_store_pool.h"
#include "service/http/metrics.h"
#include "service/http/rate_limiter.h"
#include "service/store/memory_cell_store.h"
#include "service/store/memory_session_store.h"

namespace jp::service {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

// --io-nice: a negative nice lets the I/O threads preempt other processes' CPU-bound threads on
// a busy machine (docs/benchmarks.md "Issue 12"). It needs CAP_SYS_NICE or RLIMIT_NICE; without
// them the threads stay at nice 0 and the first one says so (the packing threads are at 19
// either way, worker_pool.cpp).
void RaiseIoPriority(int nice, bool report) {
  if (nice == 0) return;
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice) != 0 && report) {
    LogJson("warn", {{"msg",
                      "cannot raise the I/O threads' priority (CAP_SYS_NICE or "
                      "RLIMIT_NICE needed); they run at nice 0"},
                     {"io_nice", nice}});
  }
}

}  // namespace

struct HttpServer::Impl {
  Impl(const ServerConfig& config) : ioc(std::max(1, config.io_threads)) {}

  asio::io_context ioc;  // declared first: destroyed last, after everything holding sockets
  std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work;
  std::vector<std::thread> threads;
  std::unique_ptr<StorePool> pool;
  std::unique_ptr<StorePool> decisions;  // session arrivals (handlers_sessions.h)
  std::unique_ptr<Metrics> metrics;
  // Null when --job-cache-bytes is 0.
  std::unique_ptr<JobDocumentCache> job_cache;
  std::unique_ptr<SessionStore> own_sessions;  // when the caller gave none
  std::unique_ptr<CellStore> own_cells;        // until UseCells
  std::unique_ptr<RateLimiter> rate_limiter;   // with UseKeys
  LiveSessions live_sessions;
  std::shared_ptr<ServerShared> shared;
  std::shared_ptr<Listener> listener;
  std::optional<asio::signal_set> signals;
  std::promise<void> signaled;
  bool running = false;
};

HttpServer::HttpServer(const ServerConfig& config, JobStore& store, WorkerMonitor* workers,
                       Env& env)
    : HttpServer(config, store, *new MemorySessionStore(env), workers, env) {
  impl_->own_sessions.reset(impl_->shared->ctx.sessions);
}

HttpServer::HttpServer(const ServerConfig& config, JobStore& store, SessionStore& sessions,
                       WorkerMonitor* workers, Env& env)
    : impl_(std::make_unique<Impl>(config)) {
  impl_->pool = std::make_unique<StorePool>(config.store_threads);
  impl_->decisions = std::make_unique<StorePool>(config.decision_threads);
  impl_->metrics = std::make_unique<Metrics>();
  if (config.job_cache_bytes > 0) {
    impl_->job_cache =
        std::make_unique<JobDocumentCache>(static_cast<std::size_t>(config.job_cache_bytes));
  }
  impl_->shared = std::make_shared<ServerShared>();
  ServerShared& shared = *impl_->shared;
  shared.config = config;
  shared.ctx.store = &store;
  shared.ctx.env = &env;
  shared.ctx.workers = workers;
  shared.ctx.metrics = impl_->metrics.get();
  shared.ctx.job_cache = impl_->job_cache.get();
  shared.ctx.config = &shared.config;
  shared.ctx.pool = impl_->pool.get();
  shared.ctx.stopping = &shared.stopping;
  shared.ctx.sessions = &sessions;
  shared.ctx.decisions = impl_->decisions.get();
  shared.ctx.live_sessions = &impl_->live_sessions;
  impl_->own_cells = std::make_unique<MemoryCellStore>(env);
  shared.ctx.cells = impl_->own_cells.get();
}

void HttpServer::UseCells(CellStore& cells) { impl_->shared->ctx.cells = &cells; }

void HttpServer::UseKeys(KeyStore& keys) {
  ServerShared& shared = *impl_->shared;
  shared.ctx.keys = &keys;
  if (shared.config.rate_limit_rps > 0) {
    impl_->rate_limiter = std::make_unique<RateLimiter>(
        shared.config.rate_limit_rps, shared.config.rate_limit_burst, *shared.ctx.env);
    shared.ctx.rate_limiter = impl_->rate_limiter.get();
  }
}

HttpServer::~HttpServer() { Stop(std::chrono::milliseconds(0)); }

Status HttpServer::Start() {
  const ServerConfig& config = impl_->shared->config;
  boost::system::error_code ec;
  tcp::resolver resolver(impl_->ioc);
  auto endpoints =
      resolver.resolve(config.host, std::to_string(config.port), tcp::resolver::passive, ec);
  if (ec || endpoints.empty()) {
    return Status::InvalidArgument("cannot resolve --host '" + config.host + "': " + ec.message());
  }
  impl_->listener = std::make_shared<Listener>(impl_->ioc, impl_->shared);
  Status opened = impl_->listener->Open(endpoints.begin()->endpoint());
  if (!opened.ok()) return opened;
  impl_->listener->Run();
  // Installed before Start() returns, so a signal sent right after "listening" is not lost.
  impl_->signals.emplace(impl_->ioc, SIGINT, SIGTERM);
  impl_->signals->async_wait([this](const boost::system::error_code& sec, int) {
    if (!sec) impl_->signaled.set_value();
  });
  impl_->work.emplace(impl_->ioc.get_executor());
  for (int i = 0; i < std::max(1, config.io_threads); ++i) {
    impl_->threads.emplace_back([this, nice = config.io_nice, first = i == 0] {
      RaiseIoPriority(nice, first);
      impl_->ioc.run();
    });
  }
  impl_->running = true;
  return Status::Ok();
}

int HttpServer::port() const { return impl_->listener ? impl_->listener->port() : 0; }

void HttpServer::WaitForSignal() { impl_->signaled.get_future().wait(); }

void HttpServer::Stop(std::chrono::milliseconds grace) {
  if (!impl_->running) return;
  impl_->running = false;
  ServerShared& shared = *impl_->shared;
  shared.stopping.store(true);
  impl_->listener->Close();
  auto deadline = std::chrono::steady_clock::now() + grace;
  while (shared.active_requests.load() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  impl_->work.reset();
  impl_->ioc.stop();
  for (std::thread& t : impl_->threads) t.join();
  impl_->threads.clear();
  // Handlers still queued on the pool hold sessions, whose sockets need the io_context: drop
  // them (and the listener) while it still exists.
  impl_->decisions->Stop();
  impl_->decisions.reset();
  impl_->pool->Stop();
  impl_->pool.reset();
  impl_->listener.reset();
  impl_->signals.reset();
}

}  // namespace jp::service
