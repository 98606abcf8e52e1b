// A packing job as the service stores it: plain data, no behaviour.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace jp::service {

enum class JobStatus { kQueued, kRunning, kSucceeded, kFailed, kCanceled };
// What a job does: pack an order (today) or execute a robot trajectory (next).
enum class JobKind { kPack, kExecute };

const char* JobKindName(JobKind k);                         // "pack", "execute"
std::optional<JobKind> ParseJobKind(const std::string& s);  // inverse of JobKindName

const char* JobStatusName(JobStatus s);                         // "queued", "running", ...
std::optional<JobStatus> ParseJobStatus(const std::string& s);  // inverse of JobStatusName
inline bool IsFinished(JobStatus s) {
  return s == JobStatus::kSucceeded || s == JobStatus::kFailed || s == JobStatus::kCanceled;
}

struct Job {
  std::string id;  // opaque, URL-safe, unguessable ("j" + 32 hex digits)
  JobKind kind = JobKind::kPack;
  JobStatus status = JobStatus::kQueued;
  std::string order_json;  // the request body exactly as accepted
  // Typed copies of what listings and event streams show, so they never re-parse order_json.
  std::string order_id;         // empty when the order has none
  std::string planner;          // e.g. "jampack"; empty when unknown (jobs from schema v1)
  std::int64_t units = 0;       // units in the order at acceptance
  std::string idempotency_key;  // empty when the client sent none
  std::string body_sha256;      // hex digest of order_json, for Idempotency-Key reuse checks
  std::string result_json;      // the plan (succeeded only)
  std::string error;            // human-readable reason (failed / canceled only)
  std::int64_t placed = 0;      // progress
  std::int64_t total = 0;
  std::int64_t created_at_ms = 0;  // Unix epoch milliseconds; 0 = not yet
  std::int64_t started_at_ms = 0;
  std::int64_t finished_at_ms = 0;
  int attempts = 0;               // times a worker claimed it
  bool cancel_requested = false;  // a running job's worker stops at its next progress tick
  std::string lease_owner;        // worker that holds a running job
  std::int64_t lease_expires_ms = 0;
  std::int64_t version = 0;    // bumped on every change; the HTTP ETag derives from it
  std::int64_t event_seq = 0;  // seq of the job's last event (0: none yet)
  std::string owner;  // id of the API key that created it; "" when keys are off (job_store.h)
};

// One entry of a job's append-only event log. seq counts from 1 per job, without gaps.
struct JobEvent {
  std::int64_t seq = 0;
  std::string type;     // "status" (written by the store on every state change); later others
  std::string payload;  // JSON text; for "status" see StatusEventPayload
  std::int64_t at_ms = 0;
};

// The "status" event's payload: the job's mutable state as a JSON object (status, placed,
// total, attempts, started_at_ms, finished_at_ms, error, cancel_requested, version).
std::string StatusEventPayload(const Job& job);

}  // namespace jp::service
