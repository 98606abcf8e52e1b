// The JobStore for several replicas: PostgreSQL (`serve --store postgres --db postgresql://...`).
// The semantics are SqliteJobStore's (see sqlite_job_store.h and job_store.h), and the same
// typed test suite runs against both; what differs is how they hold with many processes:
// - ClaimNext takes the oldest queued job with FOR UPDATE SKIP LOCKED: concurrent claimers
//   never wait for one another and never get the same job.
// - Every state change and its "status" event are one transaction (READ COMMITTED; conditional
//   UPDATEs re-check their WHERE on the row they lock, so a lost race changes nothing).
// - RecoverExpired runs in one replica at a time (a transaction-scoped advisory lock; the
//   others skip their turn and return 0), so reapers never deadlock on each other's rows.
// - Create, Requeue and recovery NOTIFY the schema's channel; SetQueuedHook LISTENs on it, so
//   an idle worker of any replica claims a new job at once rather than at its next poll.
// - ClaimCallback takes the delivery due earliest the same way (SKIP LOCKED, then a lease in
//   due_ms); a trigger on jobs.status makes a delivery due when its job finishes, as SQLite's.
// - max_queued is counted without a lock: replicas accepting at the same moment may pass it by
//   a few jobs.
// Connections: a pool (opened on demand, at most `connections`), so calls from any thread run
// concurrently. Tables live in the first schema of the connection's search_path, versioned in
// its schema_versions table (components 'jobs' and 'callbacks').
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "service/store/job_store.h"
#include "service/store/postgres_db.h"

namespace jp::service {

inline constexpr int kPostgresJobSchemaVersion = 1;
inline constexpr int kPostgresCallbackSchemaVersion = 1;  // component 'callbacks'

class PostgresJobStore final : public JobStore {
 public:
  static Result<std::unique_ptr<PostgresJobStore>> Open(const std::string& url,
                                                        Env& env = RealEnv(), int connections = 16);
  ~PostgresJobStore() override;

  // Every read is a round trip to the server.
  bool ReadsAreCheap() const override { return false; }
  void SetQueuedHook(std::function<void()> hook) override;

 private:
  PostgresJobStore(Env& env, std::unique_ptr<PgPool> pool, std::string channel)
      : JobStore(env), pool_(std::move(pool)), channel_(std::move(channel)) {}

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

  std::unique_ptr<PgPool> pool_;
  const std::string channel_;  // NOTIFY channel of this schema's queue
  std::mutex hook_mu_;         // guards listener_ (and so the hook's lifetime)
  std::unique_ptr<PgListener> listener_;
};

}  // namespace jp::service
