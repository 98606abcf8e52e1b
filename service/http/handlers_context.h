// What every HTTP handler may use. Handlers run on the store pool (never on an I/O thread) and
// answer through a Reply, possibly later (Prefer: wait, event streams).
#pragma once

#include <atomic>

#include "service/common/env.h"
#include "service/http/http_message.h"
#include "service/http/http_store_pool.h"
#include "service/http/job_document_cache.h"
#include "service/http/metrics.h"
#include "service/http/router.h"
#include "service/http/server_config.h"
#include "service/store/cell_store.h"
#include "service/store/job_store.h"
#include "service/store/key_store.h"
#include "service/store/session_store.h"

namespace jp::service {

class WorkerMonitor;
class LiveSessions;
class RateLimiter;

struct HandlerContext {
  JobStore* store = nullptr;
  Env* env = &RealEnv();             // clock and random source (request ids)
  WorkerMonitor* workers = nullptr;  // may be null: /readyz then reports not ready
  Metrics* metrics = nullptr;
  const ServerConfig* config = nullptr;
  StorePool* pool = nullptr;
  const std::atomic<bool>* stopping = nullptr;  // shutdown began: waits and streams end early
  SessionStore* sessions = nullptr;             // live-cell sessions (handlers_sessions.h)
  StorePool* decisions = nullptr;               // runs arrivals (falls back to `pool` when null)
  LiveSessions* live_sessions = nullptr;        // their planners, rebuilt from `sessions` on a miss
  CellStore* cells = nullptr;                   // robot cells, offsets, live observations
  KeyStore* keys = nullptr;               // set with --require-keys: Authorize (auth.h) checks keys
  RateLimiter* rate_limiter = nullptr;    // per key; null: no limit
  JobDocumentCache* job_cache = nullptr;  // finished jobs' documents (may be null)

  bool Stopping() const { return stopping && stopping->load(); }
};

// Maps an unexpected store error to a problem: 503 + Retry-After when retryable (kUnavailable:
// busy, locked, disk full), else 500.
HttpResponse StoreErrorProblem(const Status& status);
// Maps JobStore::Create's error to its problem: an Idempotency-Key reused with another body
// (422), a full queue (503 + Retry-After), else StoreErrorProblem.
HttpResponse CreateJobProblem(const Status& status);

// The 404 of each resource kind: one wording for an unknown id and for another tenant's
// (Authorize answers the latter), so the answer tells nothing about who owns what.
HttpResponse NoJobProblem(const std::string& id);
HttpResponse NoExecutionProblem(const std::string& id);
HttpResponse NoSessionProblem(const std::string& id);
HttpResponse NoCellProblem(const std::string& id);

// A 200/202/... response with a JSON body.
HttpResponse JsonResponse(int status, std::string body);

}  // namespace jp::service
