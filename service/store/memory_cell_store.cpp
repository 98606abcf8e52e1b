#include "service/store/memory_cell_store.h"

#include <algorithm>

namespace jp::service {

Result<CellRecord> MemoryCellStore::DoCreate(const std::string& cell_json, std::int64_t now_ms,
                                             const std::string& owner) {
  std::lock_guard<std::mutex> lock(mu_);
  CellRecord record;
  record.id = NewCellId(env());
  record.cell_json = cell_json;
  record.created_at_ms = now_ms;
  record.owner = owner;
  by_id_[record.id] = cells_.size();
  cells_.push_back(record);
  return record;
}

Result<CellRecord> MemoryCellStore::DoGet(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return Status::NotFound("no cell " + id);
  return cells_[it->second];
}

Result<std::string> MemoryCellStore::DoOwnerOf(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return Status::NotFound("no cell " + id);
  return cells_[it->second].owner;
}

Result<CellPage> MemoryCellStore::DoList(int limit, const std::optional<std::string>& owner,
                                         std::optional<PageCursor> after) {
  std::lock_guard<std::mutex> lock(mu_);
  CellPage page;
  // Newest first by (created_at_ms, seq), as the SQLite store's keyset.
  std::vector<std::size_t> order(cells_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return PageCursor{cells_[a].created_at_ms, static_cast<std::int64_t>(a + 1)} >
           PageCursor{cells_[b].created_at_ms, static_cast<std::int64_t>(b + 1)};
  });
  for (std::size_t i : order) {
    const PageCursor at{cells_[i].created_at_ms, static_cast<std::int64_t>(i + 1)};
    if (cells_[i].id.empty()) continue;  // deleted
    if (after && !(at < *after)) continue;
    if (owner && cells_[i].owner != *owner) continue;
    if (static_cast<int>(page.cells.size()) == limit) {
      const std::size_t last = by_id_[page.cells.back().id];
      page.next_page_token =
          EncodePageToken({cells_[last].created_at_ms, static_cast<std::int64_t>(last + 1)});
      break;
    }
    page.cells.push_back(cells_[i]);
  }
  return page;
}

Status MemoryCellStore::DoDelete(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return Status::NotFound("no cell " + id);
  cells_[it->second] = CellRecord{};  // a tombstone: the index stays the keyset's seq
  by_id_.erase(it);
  return Status::Ok();
}

Status MemoryCellStore::DoSetOffset(const std::string& id, const CellOffset& offset,
                                    std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return Status::NotFound("no cell " + id);
  CellOffset& stored = cells_[it->second].offset;
  const std::int64_t executions = stored.executions + 1;
  stored = offset;
  stored.updated_at_ms = now_ms;
  stored.executions = executions;
  return Status::Ok();
}

Status MemoryCellStore::DoAwait(const ObservationKey& key, std::int64_t) {
  std::lock_guard<std::mutex> lock(mu_);
  observations_.emplace(KeyOf(key), "");
  return Status::Ok();
}

Result<ObservationPosted> MemoryCellStore::DoPost(const ObservationKey& key,
                                                  const std::string& pose_json, std::int64_t) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = observations_.find(KeyOf(key));
  if (it == observations_.end()) {
    return Status::FailedPrecondition("this observation is not awaited");
  }
  if (it->second.empty()) {
    it->second = pose_json;
    return ObservationPosted::kAccepted;
  }
  if (it->second == pose_json) return ObservationPosted::kReplayed;
  return Status::AlreadyExists("another pose was received for this observation");
}

Result<std::optional<ObservationKey>> MemoryCellStore::DoPending(const std::string& execution_id) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto it = observations_.lower_bound({execution_id, 0, 0, 0});
       it != observations_.end() && std::get<0>(it->first) == execution_id; ++it) {
    if (it->second.empty()) {
      return std::optional<ObservationKey>(ObservationKey{
          execution_id, std::get<1>(it->first), std::get<2>(it->first), std::get<3>(it->first)});
    }
  }
  return std::optional<ObservationKey>();
}

Result<std::string> MemoryCellStore::DoReadObservation(const ObservationKey& key) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = observations_.find(KeyOf(key));
  if (it == observations_.end()) return Status::NotFound("this observation is not awaited");
  return it->second;
}

Status MemoryCellStore::DoDeleteObservations(const std::string& execution_id) {
  std::lock_guard<std::mutex> lock(mu_);
  observations_.erase(observations_.lower_bound({execution_id, 0, 0, 0}),
                      observations_.lower_bound({execution_id + '\0', 0, 0, 0}));
  answers_.erase(answers_.lower_bound({execution_id, ""}),
                 answers_.lower_bound({execution_id + '\0', ""}));
  return Status::Ok();
}

Result<bool> MemoryCellStore::DoInsertAnswer(const std::string& execution_id,
                                             const std::string& key,
                                             const ObservationAnswer& answer, std::int64_t) {
  std::lock_guard<std::mutex> lock(mu_);
  return answers_.emplace(std::pair{execution_id, key}, answer).second;
}

Result<std::optional<ObservationAnswer>> MemoryCellStore::DoReadAnswer(
    const std::string& execution_id, const std::string& key) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = answers_.find({execution_id, key});
  if (it == answers_.end()) return std::optional<ObservationAnswer>();
  return std::optional<ObservationAnswer>(it->second);
}

}  // namespace jp::service
