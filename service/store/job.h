// A packing job as the service stores it: plain data, no behaviour.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace jp::service {

enum class JobStatus { kQueued, kRunning, kSucceeded, kFailed, kCanceled };

const char* JobStatusName(JobStatus s);                        // "queued", "running", ...
std::optional<JobStatus> ParseJobStatus(const std::string& s);  // inverse of JobStatusName
inline bool IsFinished(JobStatus s) {
  return s == JobStatus::kSucceeded || s == JobStatus::kFailed || s == JobStatus::kCanceled;
}

struct Job {
  std::string id;                 // opaque, URL-safe, unique ("j" + 24 hex digits)
  JobStatus status = JobStatus::kQueued;
  std::string order_json;         // the request body exactly as accepted
  std::string idempotency_key;    // empty when the client sent none
  std::string body_sha256;        // hex digest of order_json, for Idempotency-Key reuse checks
  std::string result_json;        // the plan (succeeded only)
  std::string error;              // human-readable reason (failed / canceled only)
  std::int64_t placed = 0;        // progress
  std::int64_t total = 0;
  std::int64_t created_at_ms = 0; // Unix epoch milliseconds; 0 = not yet
  std::int64_t started_at_ms = 0;
  std::int64_t finished_at_ms = 0;
  int attempts = 0;               // times a worker claimed it
  bool cancel_requested = false;  // a running job's worker stops at its next progress tick
  std::string lease_owner;        // worker that holds a running job
  std::int64_t lease_expires_ms = 0;
  std::int64_t version = 0;       // bumped on every change; the HTTP ETag derives from it
};

}  // namespace jp::service
