// The durable JobStore: one SQLite database file in WAL mode with synchronous=FULL, so a job is
// on disk before Create returns (a 202 survives a crash). Writes go through one connection under
// is group-committed: every write (Create, ClaimNext, Heartbeat, Finish, ...) is an operation
// queued for the one writer connection, and whoever finds no commit in flight runs everything
// queued so far in one transaction (one fsync), each operation inside its own savepoint so a
// failing one leaves the others intact. Callers return only after the commit.
// Reads (Get, List, Counts) use a second connection and are not blocked by a commit in flight.
//
// Semantics shared with MemoryJobStore (see job_store.h for the contract):
// - Heartbeat bumps `version` only when placed/total change (lease renewal is not visible).
// - Requeue hands a job back without counting the claim: attempts is decremented, progress and
//   start time are cleared. cancel_requested is kept, so a requested cancel is never lost.
// - RecoverExpired cancels expired jobs whose cancel was requested, fails those with
//   attempts >= max_attempts and requeues the rest.
// - Every state change appends its "status" event (job_events) in the same savepoint, so the
//   log and the row never disagree, even after a crash.
// - Callback deliveries live in job_callbacks (sqlite_job_callbacks.h); a trigger makes one due
//   when its job finishes.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "service/store/job_store.h"
#include "service/store/sqlite_db.h"
#include "service/store/sqlite_job_schema.h"

namespace jp::service {

class SqliteJobStore final : public JobStore {
 public:
  // Opens (creating if needed) the database at `path` and creates or migrates its schema.
  static Result<std::unique_ptr<SqliteJobStore>> Open(const std::string& path,
                                                      Env& env = RealEnv());
  ~SqliteJobStore() override;

  // A local file in WAL mode: a single-row read never waits for the writer.
  bool ReadsAreCheap() const override { return true; }

  // Write transactions committed so far (writes / batches = the group-commit factor).
  std::int64_t write_batches() const;

  static constexpr int kSchemaVersion = kJobSchemaVersion;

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

  struct PendingWrite;
  // State shared by the operations of one batch: the queued count, counted at most once.
  struct BatchContext {
    std::optional<std::int64_t> queued;  // reset by operations that change it
  };
  using WriteOp = std::function<Status(BatchContext&)>;

  SqliteJobStore(Env& env, std::unique_ptr<SqliteConnection> writer,
                 std::unique_ptr<SqliteConnection> reader)
      : JobStore(env), writer_(std::move(writer)), reader_(std::move(reader)) {}
  // Inserts event `seq` of job `id` on the writer, inside the current operation.
  Status InsertEvent(const std::string& id, std::int64_t seq, const std::string& type,
                     const std::string& payload, std::int64_t now_ms);
  // Appends an event for `job` (whose event_seq is the last logged), advancing the row's and
  // job.event_seq (worker-appended events).
  Status LogEvent(Job& job, const std::string& type, const std::string& payload,
                  std::int64_t now_ms);
  // The "status" event of a change whose UPDATE already advanced event_seq (to job.event_seq),
  // so logging costs one INSERT and no second write of the job's row.
  Status LogStatus(const Job& job, std::int64_t now_ms) {
    return InsertEvent(job.id, job.event_seq, "status", StatusEventPayload(job), now_ms);
  }
  // Runs `op` on the writer inside the next group commit; returns its status once durable (or
  // the commit's failure).
  Status Write(const WriteOp& op);
  void CommitBatch(const std::deque<PendingWrite*>& batch);  // leader only
  Result<CreateResult> InsertOne(const NewJob& job, std::int64_t max_queued, BatchContext& ctx);
  // Why a conditional update on `id` matched nothing: kNotFound or kFailedPrecondition.
  Status ExplainMiss(const std::string& id, const std::string& worker);
  Result<std::optional<Job>> SelectOne(SqliteConnection& conn, const std::string& sql,
                                       const std::string& key);

  // Used only by the batch leader (at most one at a time, see leader_active_).
  std::unique_ptr<SqliteConnection> writer_;
  std::mutex read_mu_;  // guards reader_
  std::unique_ptr<SqliteConnection> reader_;

  // Group commit: writes queue here; the first caller to find no leader commits the queue.
  mutable std::mutex batch_mu_;
  std::condition_variable batch_done_;
  std::deque<PendingWrite*> pending_;
  bool leader_active_ = false;
  std::int64_t write_batches_ = 0;
};

}  // namespace jp::service
