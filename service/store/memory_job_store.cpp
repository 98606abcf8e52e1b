#include "service/store/memory_job_store.h"

#include <algorithm>
#include <limits>

#include "service/store/job_id.h"

namespace jp::service {

Job* MemoryJobStore::Find(const std::string& id) {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &jobs_.at(it->second);
}

Result<Job*> MemoryJobStore::Held(const std::string& id, const std::string& worker) {
  Job* job = Find(id);
  if (!job) return Status::NotFound("no job " + id);
  if (job->status != JobStatus::kRunning) {
    return Status::FailedPrecondition("job " + id + " is " + JobStatusName(job->status) +
                                      ", not running");
  }
  if (job->lease_owner != worker) {
    return Status::FailedPrecondition("job " + id + " is held by " + job->lease_owner + ", not " +
                                      worker);
  }
  return job;
}

void MemoryJobStore::Log(Job& job, const std::string& type, std::string payload,
                         std::int64_t now_ms) {
  job.event_seq += 1;
  events_[job.id].push_back({job.event_seq, type, std::move(payload), now_ms});
}

Result<CreateResult> MemoryJobStore::DoCreate(const NewJob& job, std::int64_t max_queued) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!job.idempotency_key.empty()) {
    auto it = by_key_.find({job.owner, job.idempotency_key});
    if (it != by_key_.end()) {
      const Job& found = *Find(it->second);
      if (found.body_sha256 != job.body_sha256) {
        return Status::AlreadyExists("Idempotency-Key \"" + job.idempotency_key +
                                     "\" was already used with a different body (job " + found.id +
                                     ")");
      }
      return CreateResult{found, false};
    }
  }
  if (max_queued > 0) {
    std::int64_t queued = 0;
    for (const auto& [cursor, j] : jobs_) queued += j.status == JobStatus::kQueued;
    if (queued >= max_queued) {
      return Status::ResourceExhausted("the queue is full (" + std::to_string(max_queued) +
                                       " jobs waiting)");
    }
  }
  Job j;
  j.id = NewJobId(env());
  j.kind = job.kind;
  j.order_json = job.order_json;
  j.order_id = job.order_id;
  j.planner = job.planner;
  j.units = job.total;
  j.idempotency_key = job.idempotency_key;
  j.body_sha256 = job.body_sha256;
  j.total = job.total;
  j.created_at_ms = job.now_ms;
  j.version = 1;
  j.owner = job.owner;
  PageCursor cursor{job.now_ms, next_seq_++};
  by_id_[j.id] = cursor;
  if (!j.idempotency_key.empty()) by_key_[{j.owner, j.idempotency_key}] = j.id;
  if (!job.callback_url.empty()) callbacks_[j.id].url = job.callback_url;
  LogStatus(j, job.now_ms);
  return CreateResult{jobs_[cursor] = std::move(j), true};
}

Result<Job> MemoryJobStore::DoGet(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Job* job = Find(id);
  if (!job) return Status::NotFound("no job " + id);
  return *job;
}

Result<std::string> MemoryJobStore::DoOwnerOf(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Job* job = Find(id);
  if (!job) return Status::NotFound("no job " + id);
  return job->owner;
}

Result<JobPage> MemoryJobStore::DoList(std::optional<JobStatus> status,
                                       const std::optional<std::string>& owner, int limit,
                                       std::optional<PageCursor> after) {
  std::lock_guard<std::mutex> lock(mu_);
  JobPage page;
  auto it = after ? std::make_reverse_iterator(jobs_.lower_bound(*after)) : jobs_.rbegin();
  for (; it != jobs_.rend(); ++it) {
    if (status && it->second.status != *status) continue;
    if (owner && it->second.owner != *owner) continue;
    if (static_cast<int>(page.jobs.size()) == limit) {  // one more exists: hand out a token
      page.next_page_token = EncodePageToken(by_id_.at(page.jobs.back().id));
      break;
    }
    Job summary = it->second;
    summary.order_json.clear();
    summary.result_json.clear();
    page.jobs.push_back(std::move(summary));
  }
  return page;
}

Result<std::optional<Job>> MemoryJobStore::DoClaimNext(const std::string& worker,
                                                       std::int64_t lease_ms, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& [cursor, job] : jobs_) {
    if (job.status != JobStatus::kQueued) continue;
    job.status = JobStatus::kRunning;
    job.lease_owner = worker;
    job.lease_expires_ms = now_ms + lease_ms;
    job.attempts += 1;
    job.started_at_ms = now_ms;
    job.version += 1;
    LogStatus(job, now_ms);
    return std::optional<Job>(job);
  }
  return std::optional<Job>();
}

Result<Job> MemoryJobStore::DoHeartbeat(const std::string& id, const std::string& worker,
                                        std::int64_t placed, std::int64_t total,
                                        std::int64_t lease_ms, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<Job*> held = Held(id, worker);
  if (!held.ok()) return held.status();
  Job& job = **held;
  const bool changed = job.placed != placed || job.total != total;
  if (changed) job.version += 1;
  job.placed = placed;
  job.total = total;
  job.lease_expires_ms = now_ms + lease_ms;
  if (changed && WantsStatusEvent(job, true)) LogStatus(job, now_ms);
  return job;
}

Status MemoryJobStore::DoFinish(const std::string& id, const std::string& worker, JobStatus status,
                                const std::string& result_json, const std::string& error,
                                std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<Job*> held = Held(id, worker);
  if (!held.ok()) return held.status();
  Job& job = **held;
  job.status = status;
  job.result_json = status == JobStatus::kSucceeded ? result_json : std::string();
  job.error = status == JobStatus::kSucceeded ? std::string() : error;
  job.finished_at_ms = now_ms;
  job.lease_owner.clear();
  job.lease_expires_ms = 0;
  job.version += 1;
  LogStatus(job, now_ms);
  return Status::Ok();
}

Status MemoryJobStore::DoRequeue(const std::string& id, const std::string& worker,
                                 std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<Job*> held = Held(id, worker);
  if (!held.ok()) return held.status();
  Job& job = **held;
  job.status = JobStatus::kQueued;
  job.lease_owner.clear();
  job.lease_expires_ms = 0;
  job.placed = 0;
  job.started_at_ms = 0;
  job.attempts = std::max(job.attempts - 1, 0);
  job.version += 1;
  LogStatus(job, now_ms);
  return Status::Ok();
}

Result<Job> MemoryJobStore::DoRequestCancel(const std::string& id, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Job* job = Find(id);
  if (!job) return Status::NotFound("no job " + id);
  if (IsFinished(job->status)) {
    return Status::FailedPrecondition("job " + id + " is already " + JobStatusName(job->status));
  }
  if (job->status == JobStatus::kQueued) {
    job->status = JobStatus::kCanceled;
    job->error = "canceled before it started";
    job->finished_at_ms = now_ms;
    job->version += 1;
    LogStatus(*job, now_ms);
  } else if (!job->cancel_requested) {
    job->cancel_requested = true;
    job->version += 1;
    LogStatus(*job, now_ms);
  }
  return *job;
}

Status MemoryJobStore::DoDelete(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Job* job = Find(id);
  if (!job) return Status::NotFound("no job " + id);
  if (!IsFinished(job->status)) {
    return Status::FailedPrecondition("job " + id + " is " + JobStatusName(job->status) +
                                      "; only finished jobs can be deleted");
  }
  if (!job->idempotency_key.empty()) by_key_.erase({job->owner, job->idempotency_key});
  PageCursor cursor = by_id_.at(id);
  by_id_.erase(id);
  events_.erase(id);
  callbacks_.erase(id);
  jobs_.erase(cursor);
  return Status::Ok();
}

Result<std::int64_t> MemoryJobStore::DoRecoverExpired(std::int64_t now_ms, int max_attempts) {
  const std::int64_t finished_at = now_ms;
  std::lock_guard<std::mutex> lock(mu_);
  std::int64_t recovered = 0;
  for (auto& [cursor, job] : jobs_) {
    if (job.status != JobStatus::kRunning || job.lease_expires_ms >= now_ms) continue;
    if (job.cancel_requested) {
      job.status = JobStatus::kCanceled;
      job.error = "canceled; its worker stopped before it could finish";
      job.finished_at_ms = finished_at;
    } else if (job.attempts >= max_attempts) {
      job.status = JobStatus::kFailed;
      job.error = "abandoned after " + std::to_string(job.attempts) +
                  " attempts: the worker stopped (crash or shutdown) while running it";
      job.finished_at_ms = finished_at;
    } else {
      job.status = JobStatus::kQueued;
      job.placed = 0;
      job.started_at_ms = 0;
    }
    job.lease_owner.clear();
    job.lease_expires_ms = 0;
    job.version += 1;
    LogStatus(job, now_ms);
    ++recovered;
  }
  return recovered;
}

Result<JobCounts> MemoryJobStore::DoCounts() {
  std::lock_guard<std::mutex> lock(mu_);
  JobCounts c;
  for (const auto& [cursor, job] : jobs_) {
    switch (job.status) {
      case JobStatus::kQueued: ++c.queued; break;
      case JobStatus::kRunning: ++c.running; break;
      case JobStatus::kSucceeded: ++c.succeeded; break;
      case JobStatus::kFailed: ++c.failed; break;
      case JobStatus::kCanceled: ++c.canceled; break;
    }
  }
  return c;
}

Result<std::int64_t> MemoryJobStore::DoAppendEvents(const std::string& id,
                                                    const std::string& worker,
                                                    const std::vector<NewEvent>& events,
                                                    std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<Job*> held = Held(id, worker);
  if (!held.ok()) return held.status();
  Job& job = **held;
  const std::int64_t cap = MaxEventsPerJob(job.kind);
  if (job.event_seq + static_cast<std::int64_t>(events.size()) > cap) {
    return Status::ResourceExhausted("job " + id + " would have more than " + std::to_string(cap) +
                                     " events, the most a " + JobKindName(job.kind) +
                                     " job may have");
  }
  for (const NewEvent& e : events) Log(job, e.type, e.payload, now_ms);
  return job.event_seq;
}

Result<std::vector<JobEvent>> MemoryJobStore::DoReadEvents(const std::string& id,
                                                           std::int64_t after_seq, int limit) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!Find(id)) return Status::NotFound("no job " + id);
  const std::vector<JobEvent>& log = events_[id];
  std::vector<JobEvent> out;
  // seq n sits at index n - 1: the log has no gaps.
  for (std::size_t i = static_cast<std::size_t>(after_seq);
       i < log.size() && static_cast<int>(out.size()) < limit; ++i) {
    out.push_back(log[i]);
  }
  return out;
}

Result<std::optional<CallbackDelivery>> MemoryJobStore::DoClaimCallback(
    const std::string& deliverer, std::int64_t lease_ms, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  std::optional<CallbackDelivery> earliest;
  std::int64_t earliest_due = 0;
  for (auto& [id, callback] : callbacks_) {
    const Job& job = *Find(id);
    std::optional<std::int64_t> due = callback.due_ms;
    if (!due && IsFinished(job.status)) due = job.finished_at_ms;
    if (!due || *due > now_ms || (earliest && *due >= earliest_due)) continue;
    earliest = CallbackDelivery{id, callback.url, callback.attempts, job.finished_at_ms};
    earliest_due = *due;
  }
  if (earliest) {
    Callback& callback = callbacks_.at(earliest->job_id);
    callback.due_ms = now_ms + lease_ms;
    callback.claimed_by = deliverer;
  }
  return earliest;
}

Result<std::int64_t> MemoryJobStore::DoRecordCallbackAttempt(
    const std::string& id, const std::string& deliverer, const std::string& payload,
    std::optional<std::int64_t> next_attempt_ms, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Job* job = Find(id);
  if (!job) return Status::NotFound("no job " + id);
  auto it = callbacks_.find(id);
  if (it == callbacks_.end()) {
    return Status::FailedPrecondition("job " + id + " has no callback delivery pending");
  }
  Callback& callback = it->second;
  if (callback.claimed_by != deliverer) {
    return Status::FailedPrecondition("the callback of job " + id + " is claimed by '" +
                                      callback.claimed_by + "', not " + deliverer);
  }
  Log(*job, "callback", payload, now_ms);
  callback.attempts += 1;
  if (!next_attempt_ms || callback.attempts >= kMaxCallbackAttempts) {
    callbacks_.erase(it);
  } else {
    callback.due_ms = *next_attempt_ms;
    callback.claimed_by.clear();
  }
  return job->event_seq;
}

}  // namespace jp::service
