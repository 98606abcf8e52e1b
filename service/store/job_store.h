// The one interface behind which jobs are kept. Handlers and workers see only this, so a
// PostgreSQL store for several replicas can be added without touching them. Implementations:
// SqliteJobStore (durable, the default) and MemoryJobStore (the in-memory twin for tests).
// All methods are thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/model/status.h"
#include "service/store/job.h"

namespace jp::service {

struct NewJob {
  std::string order_json;
  std::string idempotency_key;  // may be empty
  std::string body_sha256;
  std::int64_t total = 0;       // units in the order
  std::int64_t now_ms = 0;
};

struct CreateResult {
  Job job;
  bool created = false;  // false: an existing job was returned for the same Idempotency-Key
};

struct JobPage {
  std::vector<Job> jobs;
  std::string next_page_token;  // empty on the last page
};

struct JobCounts {
  std::int64_t queued = 0, running = 0, succeeded = 0, failed = 0, canceled = 0;
};

// The precondition of JobStore::Finish shared by every implementation.
Status CheckFinishStatus(JobStatus status);

class JobStore {
 public:
  virtual ~JobStore() = default;

  // Inserts a queued job, durably before returning. With an idempotency key already used:
  // same body_sha256 -> the existing job (created=false); another body -> kAlreadyExists.
  // kResourceExhausted when `max_queued` jobs are already queued (0 = no limit).
  virtual Result<CreateResult> Create(const NewJob& job, std::int64_t max_queued) = 0;
  virtual Result<Job> Get(const std::string& id) = 0;
  // Newest first. page_token is opaque; a malformed one -> kInvalidArgument.
  virtual Result<JobPage> List(std::optional<JobStatus> status, int limit,
                               const std::string& page_token) = 0;
  // Atomically moves the oldest queued job to running with a lease; nullopt when none is queued.
  virtual Result<std::optional<Job>> ClaimNext(const std::string& worker, std::int64_t lease_ms,
                                               std::int64_t now_ms) = 0;
  // Records progress and renews the lease. Returns the job (its cancel_requested tells the worker
  // to stop). kNotFound if the job is gone; kFailedPrecondition if `worker` no longer holds it.
  virtual Result<Job> Heartbeat(const std::string& id, const std::string& worker,
                                std::int64_t placed, std::int64_t total, std::int64_t lease_ms,
                                std::int64_t now_ms) = 0;
  // Ends a running job held by `worker` (status must be finished).
  virtual Status Finish(const std::string& id, const std::string& worker, JobStatus status,
                        const std::string& result_json, const std::string& error,
                        std::int64_t now_ms) = 0;
  // Puts a running job held by `worker` back in the queue (graceful shutdown).
  virtual Status Requeue(const std::string& id, const std::string& worker) = 0;
  // Queued -> canceled at once; running -> cancel_requested; finished -> kFailedPrecondition.
  virtual Result<Job> RequestCancel(const std::string& id, std::int64_t now_ms) = 0;
  // Only finished jobs; otherwise kFailedPrecondition.
  virtual Status Delete(const std::string& id) = 0;
  // Running jobs whose lease expired before now_ms (all running jobs when now_ms is INT64_MAX,
  // as at start-up) go back to the queue; those already claimed `max_attempts` times fail with a
  // reason instead. Returns how many were requeued or failed.
  virtual Result<std::int64_t> RecoverExpired(std::int64_t now_ms, int max_attempts) = 0;
  virtual Result<JobCounts> Counts() = 0;
};

}  // namespace jp::service
