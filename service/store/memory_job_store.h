// The in-memory JobStore: the SqliteJobStore's twin with identical semantics (including the page
// token format and the notes in sqlite_job_store.h), for tests and `--store memory`. Nothing
// survives the process.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <unordered_map>

#include "service/store/job_store.h"
#include "service/store/page_token.h"

namespace jp::service {

class MemoryJobStore final : public JobStore {
 public:
  Result<CreateResult> Create(const NewJob& job, std::int64_t max_queued) override;
  Result<Job> Get(const std::string& id) override;
  Result<JobPage> List(std::optional<JobStatus> status, int limit,
                       const std::string& page_token) override;
  Result<std::optional<Job>> ClaimNext(const std::string& worker, std::int64_t lease_ms,
                                       std::int64_t now_ms) override;
  Result<Job> Heartbeat(const std::string& id, const std::string& worker, std::int64_t placed,
                        std::int64_t total, std::int64_t lease_ms, std::int64_t now_ms) override;
  Status Finish(const std::string& id, const std::string& worker, JobStatus status,
                const std::string& result_json, const std::string& error,
                std::int64_t now_ms) override;
  Status Requeue(const std::string& id, const std::string& worker) override;
  Result<Job> RequestCancel(const std::string& id, std::int64_t now_ms) override;
  Status Delete(const std::string& id) override;
  Result<std::int64_t> RecoverExpired(std::int64_t now_ms, int max_attempts) override;
  Result<JobCounts> Counts() override;

 private:
  Job* Find(const std::string& id);  // nullptr when absent; caller holds mu_
  // The job `worker` holds, or why not (kNotFound / kFailedPrecondition); caller holds mu_.
  Result<Job*> Held(const std::string& id, const std::string& worker);

  std::mutex mu_;
  std::map<PageCursor, Job> jobs_;                        // in (created_at_ms, seq) order
  std::unordered_map<std::string, PageCursor> by_id_;
  std::unordered_map<std::string, std::string> by_key_;  // idempotency key -> job id
  std::int64_t next_seq_ = 1;
};

}  // namespace jp::service
