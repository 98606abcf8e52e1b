// The in-memory JobStore: the SqliteJobStore's twin with identical semantics (including the page
// token format, the event log and the notes in sqlite_job_store.h), for tests and
// `--store memory`. Nothing survives the process.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "service/store/job_store.h"
#include "service/store/page_token.h"

namespace jp::service {

class MemoryJobStore final : public JobStore {
 public:
  explicit MemoryJobStore(Env& env = RealEnv()) : JobStore(env) {}
  bool ReadsAreCheap() const override { return true; }

 private:
  Result<CreateResult> DoCreate(const NewJob& job, std::int64_t max_queued) override;
  Result<Job> DoGet(const std::string& id) override;
  Result<JobPage> DoList(std::optional<JobStatus> status, const std::optional<std::string>& owner,
                         int limit, std::optional<PageCursor> after) override;
  Result<std::string> DoOwnerOf(const std::string& id) override;
  Result<std::optional<Job>> DoClaimNext(const std::string& worker, std::int64_t lease_ms,
                                         std::int64_t now_ms) override;
  Result<Job> DoHeartbeat(const std::string& id, const std::string& worker, std::int64_t placed,
                          std::int64_t total, std::int64_t lease_ms, std::int64_t now_ms) override;
  Status DoFinish(const std::string& id, const std::string& worker, JobStatus status,
                  const std::string& result_json, const std::string& error,
                  std::int64_t now_ms) override;
  Status DoRequeue(const std::string& id, const std::string& worker, std::int64_t now_ms) override;
  Result<Job> DoRequestCancel(const std::string& id, std::int64_t now_ms) override;
  Status DoDelete(const std::string& id) override;
  Result<std::int64_t> DoRecoverExpired(std::int64_t now_ms, int max_attempts) override;
  Result<JobCounts> DoCounts() override;
  Result<std::int64_t> DoAppendEvents(const std::string& id, const std::string& worker,
                                      const std::vector<NewEvent>& events,
                                      std::int64_t now_ms) override;
  Result<std::vector<JobEvent>> DoReadEvents(const std::string& id, std::int64_t after_seq,
                                             int limit) override;
  Result<std::optional<CallbackDelivery>> DoClaimCallback(const std::string& deliverer,
                                                          std::int64_t lease_ms,
                                                          std::int64_t now_ms) override;
  Result<std::int64_t> DoRecordCallbackAttempt(const std::string& id, const std::string& deliverer,
                                               const std::string& payload,
                                               std::optional<std::int64_t> next_attempt_ms,
                                               std::int64_t now_ms) override;

  Job* Find(const std::string& id);  // nullptr when absent; caller holds mu_
  // The job `worker` holds, or why not (kNotFound / kFailedPrecondition); caller holds mu_.
  Result<Job*> Held(const std::string& id, const std::string& worker);
  // Appends an event to `job`'s log and advances its event_seq; caller holds mu_.
  void Log(Job& job, const std::string& type, std::string payload, std::int64_t now_ms);
  void LogStatus(Job& job, std::int64_t now_ms) {
    Log(job, "status", StatusEventPayload(job), now_ms);
  }

  std::mutex mu_;
  std::map<PageCursor, Job> jobs_;  // in (created_at_ms, seq) order
  std::unordered_map<std::string, PageCursor> by_id_;
  // (owner, idempotency key) -> job id: keys are scoped per owner.
  std::map<std::pair<std::string, std::string>, std::string> by_key_;
  std::unordered_map<std::string, std::vector<JobEvent>> events_;  // job id -> its log
  std::int64_t next_seq_ = 1;

  // A pending callback delivery. Before its first attempt it is due when its job finishes (read
  // from the job, so no finishing path has to remember it), then at due_ms.
  struct Callback {
    std::string url;
    int attempts = 0;
    std::optional<std::int64_t> due_ms;
    std::string claimed_by;
  };
  std::unordered_map<std::string, Callback> callbacks_;  // job id -> its pending delivery
};

}  // namespace jp::service
