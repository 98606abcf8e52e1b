// Settings of `jampacker serve`, defaults as in docs/http-contract.md.
#pragma once

#include <cstdint>
#include <string>

namespace jp::service {

struct ServerConfig {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (the listener reports the actual one)
  std::string db = "./jampacker.db";
  std::string store = "sqlite";  // or "memory" (tests only)
  int workers = 0;               // 0: std::thread::hardware_concurrency()
  int io_threads = 2;
  std::int64_t max_body_bytes = 8'388'608;
  std::int64_t max_units = 200'000;
  int header_timeout_ms = 10'000;
  int read_timeout_ms = 30'000;
  int max_connections = 1024;
  int max_connections_per_client = 128;  // from one client address
  int job_time_budget_ms = 60'000;
  std::int64_t max_queue = 10'000;
  int grace_ms = 10'000;
  int sse_heartbeat_ms = 15'000;
  // Live-cell sessions (POST /v1/sessions): open ones at once (503 + Retry-After past it; a
  // closed or deleted session frees its place), arrivals (units) and catalogue lines per session.
  std::int64_t max_sessions = 64;
  std::int64_t max_session_units = 10'000;
  std::int64_t max_session_item_types = 200;
  // API keys (README "Keys and tenants"): required when set; per-key token bucket (0 rps: none).
  bool require_keys = false;
  int rate_limit_rps = 50;
  int rate_limit_burst = 100;
  // Callbacks (README "Callbacks"): callback_url may reach private/loopback addresses; the HMAC
  // secret's file (empty: <db>.callback-secret beside a SQLite database, a random one per
  // process with --store memory); the retry schedule and one attempt's time.
  bool allow_private_callbacks = false;
  std::string callback_secret_file;
  std::int64_t callback_retry_initial_ms = 1000;
  std::int64_t callback_retry_window_ms = 3'600'000;
  int callback_timeout_ms = 10'000;
  // Finished jobs' documents kept in memory for GET /v1/jobs/{id} (job_document_cache.h); 0: none.
  std::int64_t job_cache_bytes = 64 << 20;
  // Nice of the I/O threads: below 0 they preempt other processes' CPU-bound threads on a busy
  // machine (docs/benchmarks.md); needs CAP_SYS_NICE or RLIMIT_NICE, else they stay at 0.
  int io_nice = -10;

  // Not flags: tuning and test hooks.
  int store_threads = 8;  // the pool that runs every JobStore call off the I/O threads
  // The pool that runs session arrivals (quasi-online decisions, up to their budget each), apart
  // from the store pool so that slow decisions never delay job requests.
  int decision_threads = 4;
  int sse_poll_ms = 100;   // how often an event stream re-reads its job
  int wait_poll_ms = 25;   // how often `Prefer: wait` re-reads its job
  bool access_log = true;  // one JSON line per request on stderr
  // Above 3/4 of max_connections, a connection that has waited this long without sending a
  // complete request header is closed (instead of after header_timeout_ms).
  int busy_idle_timeout_ms = 1000;
};

}  // namespace jp::service
