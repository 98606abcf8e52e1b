#include "service/http/http_job_json.h"

#include <nlohmann/json.hpp>

#include "service/common/log.h"

namespace jp::service {
namespace {

nlohmann::json TimeOrNull(std::int64_t unix_ms) {
  if (unix_ms <= 0) return nullptr;
  return FormatTimestampMs(unix_ms);
}

}  // namespace

nlohmann::json JobObject(const Job& job) {
  nlohmann::json o = {
      {"id", job.id},
      {"kind", JobKindName(job.kind)},
      {"status", JobStatusName(job.status)},
      {"order_id", nullptr},
      {"progress", {{"placed", job.placed}, {"total", job.total}}},
      {"attempts", job.attempts},
      {"created_at", TimeOrNull(job.created_at_ms)},
      {"started_at", TimeOrNull(job.started_at_ms)},
      {"finished_at", TimeOrNull(job.finished_at_ms)},
  };
  if (!job.order_id.empty()) o["order_id"] = job.order_id;  // typed column: no re-parse
  if ((job.status == JobStatus::kFailed || job.status == JobStatus::kCanceled) &&
      !job.error.empty()) {
    o["error"] = job.error;
  }
  return o;
}

std::string JobJsonText(const Job& job, bool with_result) {
  std::string text = JobObject(job).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (with_result && job.status == JobStatus::kSucceeded && !job.result_json.empty()) {
    text.pop_back();  // the closing '}'
    text += ",\"result\":";
    text += job.result_json;
    text += '}';
  }
  return text;
}

std::string JobEtag(const Job& job) {
  return "\"" + job.id + "." + std::to_string(job.version) + "\"";
}

}  // namespace jp::service
