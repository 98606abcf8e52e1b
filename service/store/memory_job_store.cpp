#include "service/store/memory_job_store.h"

#include <algorithm>
#include <limits>

#include "service/common/clock.h"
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

Result<CreateResult> MemoryJobStore::Create(const NewJob& job, std::int64_t max_queued) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!job.idempotency_key.empty()) {
    auto it = by_key_.find(job.idempotency_key);
    if (it != by_key_.end()) {
      const Job& found = *Find(it->second);
      if (found.body_sha256 != job.body_sha256) {
        return Status::AlreadyExists("Idempotency-Key \"" + job.idempotency_key +
                                     "\" was already used with a different body (job " +
                                     found.id + ")");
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
  j.id = NewJobId();
  j.order_json = job.order_json;
  j.idempotency_key = job.idempotency_key;
  j.body_sha256 = job.body_sha256;
  j.total = job.total;
  j.created_at_ms = job.now_ms;
  j.version = 1;
  PageCursor cursor{job.now_ms, next_seq_++};
  by_id_[j.id] = cursor;
  if (!j.idempotency_key.empty()) by_key_[j.idempotency_key] = j.id;
  return CreateResult{jobs_[cursor] = std::move(j), true};
}

Result<Job> MemoryJobStore::Get(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Job* job = Find(id);
  if (!job) return Status::NotFound("no job " + id);
  return *job;
}

Result<JobPage> MemoryJobStore::List(std::optional<JobStatus> status, int limit,
                                     const std::string& page_token) {
  if (limit < 1) return Status::InvalidArgument("limit must be >= 1");
  std::optional<PageCursor> after;
  if (!page_token.empty()) {
    after = DecodePageToken(page_token);
    if (!after) return Status::InvalidArgument("malformed page_token");
  }
  std::lock_guard<std::mutex> lock(mu_);
  JobPage page;
  auto it = after ? std::make_reverse_iterator(jobs_.lower_bound(*after)) : jobs_.rbegin();
  for (; it != jobs_.rend(); ++it) {
    if (status && it->second.status != *status) continue;
    if (static_cast<int>(page.jobs.size()) == limit) {  // one more exists: hand out a token
      page.next_page_token = EncodePageToken(by_id_.at(page.jobs.back().id));
      break;
    }
    page.jobs.push_back(it->second);
  }
  return page;
}

Result<std::optional<Job>> MemoryJobStore::ClaimNext(const std::string& worker,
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
    return std::optional<Job>(job);
  }
  return std::optional<Job>();
}

Result<Job> MemoryJobStore::Heartbeat(const std::string& id, const std::string& worker,
                                      std::int64_t placed, std::int64_t total,
                                      std::int64_t lease_ms, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<Job*> held = Held(id, worker);
  if (!held.ok()) return held.status();
  Job& job = **held;
  if (job.placed != placed || job.total != total) job.version += 1;
  job.placed = placed;
  job.total = total;
  job.lease_expires_ms = now_ms + lease_ms;
  return job;
}

Status MemoryJobStore::Finish(const std::string& id, const std::string& worker, JobStatus status,
                              const std::string& result_json, const std::string& error,
                              std::int64_t now_ms) {
  if (Status s = CheckFinishStatus(status); !s.ok()) return s;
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
  return Status::Ok();
}

Status MemoryJobStore::Requeue(const std::string& id, const std::string& worker) {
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
  return Status::Ok();
}

Result<Job> MemoryJobStore::RequestCancel(const std::string& id, std::int64_t now_ms) {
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
  } else if (!job->cancel_requested) {
    job->cancel_requested = true;
    job->version += 1;
  }
  return *job;
}

Status MemoryJobStore::Delete(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Job* job = Find(id);
  if (!job) return Status::NotFound("no job " + id);
  if (!IsFinished(job->status)) {
    return Status::FailedPrecondition("job " + id + " is " + JobStatusName(job->status) +
                                      "; only finished jobs can be deleted");
  }
  if (!job->idempotency_key.empty()) by_key_.erase(job->idempotency_key);
  PageCursor cursor = by_id_.at(id);
  by_id_.erase(id);
  jobs_.erase(cursor);
  return Status::Ok();
}

Result<std::int64_t> MemoryJobStore::RecoverExpired(std::int64_t now_ms, int max_attempts) {
  if (max_attempts < 1) return Status::InvalidArgument("max_attempts must be >= 1");
  const bool all = now_ms == std::numeric_limits<std::int64_t>::max();
  const std::int64_t finished_at = all ? NowMs() : now_ms;
  std::lock_guard<std::mutex> lock(mu_);
  std::int64_t recovered = 0;
  for (auto& [cursor, job] : jobs_) {
    if (job.status != JobStatus::kRunning || (!all && job.lease_expires_ms >= now_ms)) continue;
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
    ++recovered;
  }
  return recovered;
}

Result<JobCounts> MemoryJobStore::Counts() {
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

}  // namespace jp::service
