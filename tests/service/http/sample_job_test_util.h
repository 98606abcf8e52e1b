// A finished pack job with every field set, shared by the job JSON and SSE event tests.
#pragma once

#include "service/store/job.h"

namespace jp::service {

inline Job SampleJob() {
  Job job;
  job.id = "j0123456789abcdef01234567";
  job.status = JobStatus::kSucceeded;
  job.order_json = R"({"bin":{"size":[1,1,1]},"meta":{"order_id":"inner"},"order_id":"PO-7"})";
  job.order_id = "PO-7";
  job.result_json = R"({"bins":[],"unpacked":[]})";
  job.placed = 3;
  job.total = 4;
  job.attempts = 1;
  job.created_at_ms = 1'797'222'627'123;  // 2026-12-14T04:30:27.123Z
  job.started_at_ms = 1'797'222'627'200;
  job.finished_at_ms = 0;
  job.version = 9;
  return job;
}

}  // namespace jp::service
