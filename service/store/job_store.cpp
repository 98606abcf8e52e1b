#include "service/store/job_store.h"

#include <string>

namespace jp::service {
namespace {

Status NonEmpty(const std::string& value, const char* what) {
  if (!value.empty()) return Status::Ok();
  return Status::InvalidArgument(std::string(what) + " must not be empty");
}

Status Positive(std::int64_t value, const char* what) {
  if (value > 0) return Status::Ok();
  return Status::InvalidArgument(std::string(what) + " must be > 0");
}

}  // namespace

Status CheckFinishStatus(JobStatus status) {
  if (IsFinished(status)) return Status::Ok();
  return Status::InvalidArgument(std::string("Finish needs a finished status, not ") +
                                 JobStatusName(status));
}

Result<Job> UnchangedCancelResult(const std::string& id, std::optional<Job> job) {
  if (!job) return Status::NotFound("no job " + id);
  if (IsFinished(job->status)) {
    return Status::FailedPrecondition("job " + id + " is already " + JobStatusName(job->status));
  }
  return std::move(*job);
}

bool WantsStatusEvent(const Job& job, bool progress_only) {
  return !progress_only || job.event_seq < kMaxProgressEventSeq;
}

Result<CreateResult> JobStore::Create(const NewJob& job, std::int64_t max_queued) {
  if (Status s = NonEmpty(job.order_json, "order_json"); !s.ok()) return s;
  if (max_queued < 0) return Status::InvalidArgument("max_queued must be >= 0");
  if (job.total < 0) return Status::InvalidArgument("total must be >= 0");
  return DoCreate(job, max_queued);
}

Result<Job> JobStore::Get(const std::string& id) {
  if (id.empty()) return Status::NotFound("no job with an empty id");
  return DoGet(id);
}

Result<JobPage> JobStore::List(std::optional<JobStatus> status, int limit,
                               const std::string& page_token,
                               const std::optional<std::string>& owner) {
  if (limit < 1) return Status::InvalidArgument("limit must be >= 1");
  std::optional<PageCursor> after;
  if (!page_token.empty()) {
    after = DecodePageToken(page_token);
    if (!after) return Status::InvalidArgument("malformed page_token");
  }
  return DoList(status, owner, limit, after);
}

Result<std::string> JobStore::OwnerOf(const std::string& id) {
  if (id.empty()) return Status::NotFound("no job with an empty id");
  return DoOwnerOf(id);
}

Result<std::optional<Job>> JobStore::ClaimNext(const std::string& worker, std::int64_t lease_ms,
                                               std::int64_t now_ms) {
  if (Status s = NonEmpty(worker, "worker"); !s.ok()) return s;
  if (Status s = Positive(lease_ms, "lease_ms"); !s.ok()) return s;
  return DoClaimNext(worker, lease_ms, now_ms);
}

Result<Job> JobStore::Heartbeat(const std::string& id, const std::string& worker,
                                std::int64_t placed, std::int64_t total, std::int64_t lease_ms,
                                std::int64_t now_ms) {
  if (Status s = NonEmpty(worker, "worker"); !s.ok()) return s;
  if (Status s = Positive(lease_ms, "lease_ms"); !s.ok()) return s;
  if (placed < 0 || total < 0) return Status::InvalidArgument("progress must be >= 0");
  return DoHeartbeat(id, worker, placed, total, lease_ms, now_ms);
}

Status JobStore::Finish(const std::string& id, const std::string& worker, JobStatus status,
                        const std::string& result_json, const std::string& error,
                        std::int64_t now_ms) {
  if (Status s = CheckFinishStatus(status); !s.ok()) return s;
  if (Status s = NonEmpty(worker, "worker"); !s.ok()) return s;
  return DoFinish(id, worker, status, result_json, error, now_ms);
}

Status JobStore::Requeue(const std::string& id, const std::string& worker) {
  if (Status s = NonEmpty(worker, "worker"); !s.ok()) return s;
  return DoRequeue(id, worker, env_.NowMs());
}

Result<Job> JobStore::RequestCancel(const std::string& id, std::int64_t now_ms) {
  return DoRequestCancel(id, now_ms);
}

Status JobStore::Delete(const std::string& id) { return DoDelete(id); }

Result<std::int64_t> JobStore::RecoverExpired(std::int64_t now_ms, int max_attempts) {
  if (max_attempts < 1) return Status::InvalidArgument("max_attempts must be >= 1");
  return DoRecoverExpired(now_ms, max_attempts);
}

Result<JobCounts> JobStore::Counts() { return DoCounts(); }

std::int64_t MaxEventsPerJob(JobKind kind) {
  return kind == JobKind::kExecute ? kMaxExecuteEventsPerJob : kMaxEventsPerJob;
}

namespace {

Status CheckEvent(const std::string& type, const std::string& payload) {
  if (Status s = NonEmpty(type, "event type"); !s.ok()) return s;
  if (type == "status") return Status::InvalidArgument("\"status\" events are the store's own");
  if (type.size() > 64) return Status::InvalidArgument("event type is longer than 64 bytes");
  for (char c : type) {  // it becomes an SSE "event:" line
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) {
      return Status::InvalidArgument("event type must be [a-z0-9_-]+");
    }
  }
  if (payload.size() > kMaxEventPayloadBytes) {
    return Status::InvalidArgument("event payload is larger than " +
                                   std::to_string(kMaxEventPayloadBytes) + " bytes");
  }
  if (payload.find('\n') != std::string::npos || payload.find('\r') != std::string::npos) {
    return Status::InvalidArgument("event payload must be one line (compact JSON)");
  }
  return Status::Ok();
}

}  // namespace

Result<std::int64_t> JobStore::AppendEvent(const std::string& id, const std::string& worker,
                                           const std::string& type, const std::string& payload,
                                           std::int64_t now_ms) {
  return AppendEvents(id, worker, {{type, payload}}, now_ms);
}

Result<std::int64_t> JobStore::AppendEvents(const std::string& id, const std::string& worker,
                                            const std::vector<NewEvent>& events,
                                            std::int64_t now_ms) {
  if (Status s = NonEmpty(worker, "worker"); !s.ok()) return s;
  if (events.empty()) return Status::InvalidArgument("no events to append");
  for (const NewEvent& e : events) {
    if (Status s = CheckEvent(e.type, e.payload); !s.ok()) return s;
  }
  return DoAppendEvents(id, worker, events, now_ms);
}

Result<std::vector<JobEvent>> JobStore::ReadEvents(const std::string& id, std::int64_t after_seq,
                                                   int limit) {
  if (after_seq < 0) return Status::InvalidArgument("after_seq must be >= 0");
  if (limit < 1 || limit > kMaxEventPage) {
    return Status::InvalidArgument("limit must be from 1 to " + std::to_string(kMaxEventPage));
  }
  if (id.empty()) return Status::NotFound("no job with an empty id");
  return DoReadEvents(id, after_seq, limit);
}

Result<std::optional<CallbackDelivery>> JobStore::ClaimCallback(const std::string& deliverer,
                                                                std::int64_t lease_ms,
                                                                std::int64_t now_ms) {
  if (Status s = NonEmpty(deliverer, "deliverer"); !s.ok()) return s;
  if (Status s = Positive(lease_ms, "lease_ms"); !s.ok()) return s;
  return DoClaimCallback(deliverer, lease_ms, now_ms);
}

Result<std::int64_t> JobStore::RecordCallbackAttempt(const std::string& id,
                                                     const std::string& deliverer,
                                                     const std::string& payload,
                                                     std::optional<std::int64_t> next_attempt_ms,
                                                     std::int64_t now_ms) {
  if (Status s = NonEmpty(deliverer, "deliverer"); !s.ok()) return s;
  if (Status s = CheckEvent("callback", payload); !s.ok()) return s;
  if (id.empty()) return Status::NotFound("no job with an empty id");
  return DoRecordCallbackAttempt(id, deliverer, payload, next_attempt_ms, now_ms);
}

}  // namespace jp::service
