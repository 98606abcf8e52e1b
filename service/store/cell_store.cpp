#include "service/store/cell_store.h"

#include <algorithm>
#include <cmath>

namespace jp::service {

std::string NewCellId(Env& env) { return "c" + RandomHex(env, 16); }

namespace {

Status CheckKey(const ObservationKey& key) {
  if (key.execution_id.empty()) return Status::InvalidArgument("execution id must not be empty");
  if (key.bin < 0 || key.step < 0 || key.attempt < 0) {
    return Status::InvalidArgument("bin, step and attempt must be >= 0");
  }
  return Status::Ok();
}

}  // namespace

Result<CellRecord> CellStore::Create(const std::string& cell_json, std::int64_t now_ms,
                                     const std::string& owner) {
  if (cell_json.empty()) return Status::InvalidArgument("a cell needs its document");
  if (cell_json.size() > kMaxCellJsonBytes) {
    return Status::InvalidArgument("a cell document is at most " +
                                   std::to_string(kMaxCellJsonBytes) + " bytes");
  }
  return DoCreate(cell_json, now_ms, owner);
}

Result<CellRecord> CellStore::Get(const std::string& id) {
  if (id.empty()) return Status::NotFound("no cell with an empty id");
  return DoGet(id);
}

Result<std::string> CellStore::OwnerOf(const std::string& id) {
  if (id.empty()) return Status::NotFound("no cell with an empty id");
  return DoOwnerOf(id);
}

Result<CellPage> CellStore::List(int limit, const std::string& page_token,
                                 const std::optional<std::string>& owner) {
  if (limit < 1 || limit > kMaxCellPage) {
    return Status::InvalidArgument("limit must be from 1 to " + std::to_string(kMaxCellPage));
  }
  std::optional<PageCursor> after;
  if (!page_token.empty()) {
    after = DecodePageToken(page_token);
    if (!after) return Status::InvalidArgument("malformed page_token");
  }
  return DoList(limit, owner, after);
}

Status CellStore::SetOffset(const std::string& id, const CellOffset& offset, std::int64_t now_ms) {
  for (double v : {offset.x, offset.y, offset.z, offset.yaw}) {
    if (!std::isfinite(v)) return Status::InvalidArgument("an offset must be finite");
  }
  return DoSetOffset(id, offset, now_ms);
}

Status CellStore::Delete(const std::string& id) {
  if (id.empty()) return Status::NotFound("no cell with an empty id");
  return DoDelete(id);
}

Result<ObservationAnswer> CellStore::KeepObservationAnswer(const std::string& execution_id,
                                                           const std::string& key,
                                                           const ObservationAnswer& answer,
                                                           std::int64_t now_ms) {
  if (key.empty() || key.size() > 255) {
    return Status::InvalidArgument("an idempotency key has 1 to 255 characters");
  }
  if (answer.body.size() > kMaxObservationBytes) {
    return Status::InvalidArgument("an observation answer is at most " +
                                   std::to_string(kMaxObservationBytes) + " bytes");
  }
  Result<bool> inserted = DoInsertAnswer(execution_id, key, answer, now_ms);
  if (!inserted.ok()) return inserted.status();
  if (*inserted) return answer;
  Result<std::optional<ObservationAnswer>> kept = DoReadAnswer(execution_id, key);
  if (!kept.ok()) return kept.status();
  if (!kept->has_value()) return Status::Unavailable("a kept answer vanished; retry");
  return std::move(**kept);
}

Result<std::optional<ObservationAnswer>> CellStore::KeptObservationAnswer(
    const std::string& execution_id, const std::string& key) {
  return DoReadAnswer(execution_id, key);
}

Status CellStore::Await(const ObservationKey& key, std::int64_t now_ms) {
  if (Status s = CheckKey(key); !s.ok()) return s;
  return DoAwait(key, now_ms);
}

Result<ObservationPosted> CellStore::Post(const ObservationKey& key, const std::string& pose_json,
                                          std::int64_t now_ms) {
  if (Status s = CheckKey(key); !s.ok()) return s;
  if (pose_json.empty() || pose_json.size() > kMaxObservationBytes) {
    return Status::InvalidArgument("an observation is 1 to " +
                                   std::to_string(kMaxObservationBytes) + " bytes of JSON");
  }
  Result<ObservationPosted> posted = DoPost(key, pose_json, now_ms);
  if (posted.ok()) {
    {
      std::lock_guard<std::mutex> lock(wait_mu_);
      ++posts_;
    }
    posted_.notify_all();
  }
  return posted;
}

Result<std::optional<ObservationKey>> CellStore::Pending(const std::string& execution_id) {
  return DoPending(execution_id);
}

Result<std::string> CellStore::WaitObservation(const ObservationKey& key,
                                               std::chrono::steady_clock::time_point deadline,
                                               std::chrono::milliseconds poll,
                                               const std::function<bool()>& stop) {
  if (Status s = CheckKey(key); !s.ok()) return s;
  poll = std::max(poll, std::chrono::milliseconds(1));
  for (;;) {
    std::uint64_t seen;
    {
      std::lock_guard<std::mutex> lock(wait_mu_);
      seen = posts_;
    }
    // Read after noting the post count: a Post between the read and the wait bumps it, so the
    // wait below returns at once instead of missing it.
    Result<std::string> pose = DoReadObservation(key);
    if (!pose.ok()) return pose.status();
    if (!pose->empty()) return pose;
    if (stop && stop()) return Status::Cancelled("canceled while waiting for an observation");
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      return Status::DeadlineExceeded("no observation for bin " + std::to_string(key.bin) +
                                      " step " + std::to_string(key.step) + " attempt " +
                                      std::to_string(key.attempt) + " before the deadline");
    }
    std::unique_lock<std::mutex> lock(wait_mu_);
    posted_.wait_until(lock, std::min(deadline, now + poll), [&] { return posts_ != seen; });
  }
}

Status CellStore::DeleteObservations(const std::string& execution_id) {
  return DoDeleteObservations(execution_id);
}

}  // namespace jp::service
