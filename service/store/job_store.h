// The one interface behind which jobs are kept. Handlers and workers see only this, so a
// PostgreSQL store for several replicas can be added without touching them. Implementations:
// SqliteJobStore (durable, the default) and MemoryJobStore (the in-memory twin for tests).
//
// Non-virtual interface: the public methods validate their arguments (the same way for every
// store) and then call the private Do* hooks, which implement storage only. All methods are
// thread-safe.
//
// The event log: every change of a job's state (create, claim, progress, cancel, finish,
// requeue, recovery) appends a "status" event in the same transaction, so a reader resuming
// after seq N never misses or repeats a change, across restarts too. Progress-only events stop
// once a job has kMaxProgressEventSeq events (the worker's heartbeat interval throttles them
// before that); state changes are always logged. Workers may append their own event types.
//
// Owners (tenants): every job records the id of the API key that created it ("" when the
// server runs without keys). The store only records and filters by it: List takes an owner
// filter (so pages stay keyset-exact per tenant), Idempotency-Keys are scoped per owner (one
// tenant's key never finds another's job), and OwnerOf answers the HTTP layer's visibility check
// without reading a whole job.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/model/status.h"
#include "service/common/env.h"
#include "service/store/job.h"
#include "service/store/page_token.h"

namespace jp::service {

struct NewJob {
  JobKind kind = JobKind::kPack;
  std::string order_json;
  std::string order_id;  // typed copies for listings (may be empty)
  std::string planner;
  std::string idempotency_key;  // may be empty
  std::string body_sha256;
  std::int64_t total = 0;  // units in the order
  std::int64_t now_ms = 0;
  std::string owner;  // the creating API key's id, "" when keys are off
  // Where to POST the job document once the job finishes (a validated http(s) URL, see
  // api/callback_url.h); empty: nowhere. The store keeps the delivery (ClaimCallback).
  std::string callback_url;
};

struct CreateResult {
  Job job;
  bool created = false;  // false: an existing job was returned for the same Idempotency-Key
};

struct JobPage {
  std::vector<Job> jobs;
  std::string next_page_token;  // empty on the last page
};

// A job's callback delivery as ClaimCallback hands it to a deliverer.
struct CallbackDelivery {
  std::string job_id;
  std::string url;
  int attempts = 0;                 // attempts recorded before this one
  std::int64_t finished_at_ms = 0;  // the job's: the retry window counts from it
};

struct JobCounts {
  std::int64_t queued = 0, running = 0, succeeded = 0, failed = 0, canceled = 0;
};

// Bounds of the event log (see the header comment).
inline constexpr std::int64_t kMaxProgressEventSeq = 1000;
inline constexpr std::int64_t kMaxEventsPerJob = 2000;  // a pack job's appended events stop here
// An execute job streams its trajectory through the log: every segment, attempt, sensed pose
// and score of up to api::kMaxExecutionPlacements boxes (about 15 events a box without retries,
// 4 attempts of about 10 events each at worst), so its cap is larger.
inline constexpr std::int64_t kMaxExecuteEventsPerJob = 200'000;
std::int64_t MaxEventsPerJob(JobKind kind);
inline constexpr int kMaxEventPage = 1000;  // ReadEvents' largest limit
inline constexpr std::size_t kMaxEventPayloadBytes = 64 * 1024;
// A delivery ends after this many recorded attempts, whatever the deliverer asks: this bounds
// the "callback" events a finished job gets beyond MaxEventsPerJob.
inline constexpr int kMaxCallbackAttempts = 50;

// The precondition of JobStore::Finish shared by every implementation.
Status CheckFinishStatus(JobStatus status);
// RequestCancel's answer when its update changed no row, from the job as read after it: gone
// (kNotFound), finished already (kFailedPrecondition), or running with a cancel requested.
Result<Job> UnchangedCancelResult(const std::string& id, std::optional<Job> job);
// Whether a change to `job` (event_seq still the last logged one) earns a "status"
// event: always, except a progress-only change past kMaxProgressEventSeq.
bool WantsStatusEvent(const Job& job, bool progress_only);

class JobStore {
 public:
  explicit JobStore(Env& env) : env_(env) {}
  virtual ~JobStore() = default;
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // Inserts a queued job, durably before returning. With an idempotency key already used by
  // the same owner:
  // same body_sha256 -> the existing job (created=false); another body -> kAlreadyExists.
  // kResourceExhausted when `max_queued` jobs are already queued (0 = no limit).
  Result<CreateResult> Create(const NewJob& job, std::int64_t max_queued);
  Result<Job> Get(const std::string& id);
  // Newest first, without order_json and result_json (a listing shows neither, and a plan can
  // be megabytes): the typed columns carry what it shows. page_token is opaque; a malformed
  // one -> kInvalidArgument. `owner`: only that owner's jobs (nullopt: everyone's).
  Result<JobPage> List(std::optional<JobStatus> status, int limit, const std::string& page_token,
                       const std::optional<std::string>& owner = std::nullopt);
  // The owner of job `id` (kNotFound), a single-column read.
  Result<std::string> OwnerOf(const std::string& id);
  // Atomically moves the oldest queued job to running with a lease; nullopt when none is queued.
  Result<std::optional<Job>> ClaimNext(const std::string& worker, std::int64_t lease_ms,
                                       std::int64_t now_ms);
  // Records progress and renews the lease. Returns the job (its cancel_requested tells the worker
  // to stop). kNotFound if the job is gone; kFailedPrecondition if `worker` no longer holds it.
  Result<Job> Heartbeat(const std::string& id, const std::string& worker, std::int64_t placed,
                        std::int64_t total, std::int64_t lease_ms, std::int64_t now_ms);
  // Ends a running job held by `worker` (status must be finished).
  Status Finish(const std::string& id, const std::string& worker, JobStatus status,
                const std::string& result_json, const std::string& error, std::int64_t now_ms);
  // Puts a running job held by `worker` back in the queue (graceful shutdown).
  Status Requeue(const std::string& id, const std::string& worker);
  // Queued -> canceled at once; running -> cancel_requested; finished -> kFailedPrecondition.
  Result<Job> RequestCancel(const std::string& id, std::int64_t now_ms);
  // Only finished jobs (their events go with them); otherwise kFailedPrecondition.
  Status Delete(const std::string& id);
  // Running jobs whose lease expired before now_ms go back to the queue; those already claimed
  // `max_attempts` times fail with a reason instead, those with a cancel requested are canceled.
  // Jobs with a live lease are never touched, whoever holds them: that is what lets replicas
  // share one store and restart independently. Returns how many were requeued or failed.
  Result<std::int64_t> RecoverExpired(std::int64_t now_ms, int max_attempts);
  Result<JobCounts> Counts();

  // Appends an event of `type` (not "status", which the store writes itself) to a running job
  // held by `worker`; returns its seq. kResourceExhausted past MaxEventsPerJob(kind).
  Result<std::int64_t> AppendEvent(const std::string& id, const std::string& worker,
                                   const std::string& type, const std::string& payload,
                                   std::int64_t now_ms);
  // Appends several events in one transaction (one durable write), all or none: seqs are
  // consecutive, the last is returned. kResourceExhausted when they would pass the cap.
  struct NewEvent {
    std::string type;
    std::string payload;
  };
  Result<std::int64_t> AppendEvents(const std::string& id, const std::string& worker,
                                    const std::vector<NewEvent>& events, std::int64_t now_ms);
  // Up to `limit` (1..kMaxEventPage) events with seq > after_seq, in seq order. kNotFound when
  // the job does not exist.
  Result<std::vector<JobEvent>> ReadEvents(const std::string& id, std::int64_t after_seq,
                                           int limit);

  // Callback deliveries. A job created with a callback_url has one, due from the moment the job
  // finishes (whichever way: Finish, a cancel, recovery) until RecordCallbackAttempt ends it.
  // It is kept in the store, so deliveries pending at a restart resume; deleting the job drops
  // it. Delivery is at least once: a deliverer that crashes after POSTing and before recording
  // leaves the attempt to be made again.
  //
  // Claims the delivery due earliest (due at or before now_ms) for `deliverer` until now_ms +
  // lease_ms: no other claim returns it meanwhile, so deliverers sharing a store (replicas)
  // never post the same attempt at once; an unrecorded claim is due again when it runs out.
  Result<std::optional<CallbackDelivery>> ClaimCallback(const std::string& deliverer,
                                                        std::int64_t lease_ms, std::int64_t now_ms);
  // Records an attempt of the delivery `deliverer` claimed: appends a "callback" event with
  // `payload` to the finished job (the one event a finished job gets; it leaves the job's
  // version alone and is not counted against MaxEventsPerJob) and makes the next attempt due at
  // `next_attempt_ms`, or ends the delivery (nullopt, or kMaxCallbackAttempts reached). Returns
  // the event's seq. kNotFound when the job is gone; kFailedPrecondition when `deliverer` no
  // longer holds the claim (it ran out and another deliverer took it) or none is pending.
  Result<std::int64_t> RecordCallbackAttempt(const std::string& id, const std::string& deliverer,
                                             const std::string& payload,
                                             std::optional<std::int64_t> next_attempt_ms,
                                             std::int64_t now_ms);

  // True when Get is a local read that never waits for I/O or a writer (SQLite in WAL mode,
  // memory), so the HTTP layer may call it on an I/O thread; a network store says false.
  virtual bool ReadsAreCheap() const = 0;
  // A store shared by several processes calls `hook` (on a thread of its own) when a job may
  // have been queued by another process, so idle workers claim it at once instead of at their
  // next poll; an empty hook stops the calls (none is running once this returns). Default: no
  // other process can queue jobs, so there is nothing to watch.
  virtual void SetQueuedHook(std::function<void()> hook) { (void)hook; }

 protected:
  Env& env() const { return env_; }

 private:
  // Storage only: the arguments have been validated by the public method of the same name.
  virtual Result<CreateResult> DoCreate(const NewJob& job, std::int64_t max_queued) = 0;
  virtual Result<Job> DoGet(const std::string& id) = 0;
  virtual Result<JobPage> DoList(std::optional<JobStatus> status,
                                 const std::optional<std::string>& owner, int limit,
                                 std::optional<PageCursor> after) = 0;
  virtual Result<std::string> DoOwnerOf(const std::string& id) = 0;
  virtual Result<std::optional<Job>> DoClaimNext(const std::string& worker, std::int64_t lease_ms,
                                                 std::int64_t now_ms) = 0;
  virtual Result<Job> DoHeartbeat(const std::string& id, const std::string& worker,
                                  std::int64_t placed, std::int64_t total, std::int64_t lease_ms,
                                  std::int64_t now_ms) = 0;
  virtual Status DoFinish(const std::string& id, const std::string& worker, JobStatus status,
                          const std::string& result_json, const std::string& error,
                          std::int64_t now_ms) = 0;
  virtual Status DoRequeue(const std::string& id, const std::string& worker,
                           std::int64_t now_ms) = 0;
  virtual Result<Job> DoRequestCancel(const std::string& id, std::int64_t now_ms) = 0;
  virtual Status DoDelete(const std::string& id) = 0;
  virtual Result<std::int64_t> DoRecoverExpired(std::int64_t now_ms, int max_attempts) = 0;
  virtual Result<JobCounts> DoCounts() = 0;
  // At least one event, each validated.
  virtual Result<std::int64_t> DoAppendEvents(const std::string& id, const std::string& worker,
                                              const std::vector<NewEvent>& events,
                                              std::int64_t now_ms) = 0;
  virtual Result<std::vector<JobEvent>> DoReadEvents(const std::string& id, std::int64_t after_seq,
                                                     int limit) = 0;
  virtual Result<std::optional<CallbackDelivery>> DoClaimCallback(const std::string& deliverer,
                                                                  std::int64_t lease_ms,
                                                                  std::int64_t now_ms) = 0;
  // The payload is a valid event payload.
  virtual Result<std::int64_t> DoRecordCallbackAttempt(const std::string& id,
                                                       const std::string& deliverer,
                                                       const std::string& payload,
                                                       std::optional<std::int64_t> next_attempt_ms,
                                                       std::int64_t now_ms) = 0;

  Env& env_;
};

}  // namespace jp::service
