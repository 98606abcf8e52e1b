#include "service/store/job.h"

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

}  // namespace jp::service
