#include "service/store/job.h"

#include <nlohmann/json.hpp>

namespace jp::service {

const char* JobStatusName(JobStatus s) {
  switch (s) {
    case JobStatus::kQueued: return "queued";
    case JobStatus::kRunning: return "running";
    case JobStatus::kSucceeded: return "succeeded";
    case JobStatus::kFailed: return "failed";
    case JobStatus::kCanceled: return "canceled";
  }
  return "unknown";
}

std::optional<JobStatus> ParseJobStatus(const std::string& s) {
  for (JobStatus v : {JobStatus::kQueued, JobStatus::kRunning, JobStatus::kSucceeded,
                      JobStatus::kFailed, JobStatus::kCanceled}) {
    if (s == JobStatusName(v)) return v;
  }
  return std::nullopt;
}

const char* JobKindName(JobKind k) {
  switch (k) {
    case JobKind::kPack: return "pack";
    case JobKind::kExecute: return "execute";
  }
  return "unknown";
}

std::optional<JobKind> ParseJobKind(const std::string& s) {
  for (JobKind v : {JobKind::kPack, JobKind::kExecute}) {
    if (s == JobKindName(v)) return v;
  }
  return std::nullopt;
}

std::string StatusEventPayload(const Job& job) {
  nlohmann::json o = {{"status", JobStatusName(job.status)},
                      {"placed", job.placed},
                      {"total", job.total},
                      {"attempts", job.attempts},
                      {"started_at_ms", job.started_at_ms},
                      {"finished_at_ms", job.finished_at_ms},
                      {"error", job.error},
                      {"cancel_requested", job.cancel_requested},
                      {"version", job.version}};
  return o.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace jp::service
