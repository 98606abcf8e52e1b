#include "service/http/job_document_cache.h"

namespace jp::service {

std::optional<JobDocumentCache::Document> JobDocumentCache::Find(std::string_view id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto found = by_id_.find(id);
  if (found == by_id_.end()) return std::nullopt;
  auto it = found->second;
  if (Clock::now() - it->stored >= fresh_for_) {
    EraseLocked(it);  // re-read from the store, which may have lost it to another replica
    return std::nullopt;
  }
  lru_.splice(lru_.begin(), lru_, it);
  return it->document;
}

bool JobDocumentCache::Contains(std::string_view id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto found = by_id_.find(id);
  return found != by_id_.end() && Clock::now() - found->second->stored < fresh_for_;
}

void JobDocumentCache::Insert(const Job& job, std::string etag, std::string body) {
  if (!IsFinished(job.status)) return;
  const std::size_t cost = job.id.size() + etag.size() + body.size() + kEntryOverhead;
  if (cost > max_bytes_ / 8) return;  // one huge plan must not flush everything else
  std::lock_guard<std::mutex> lock(mu_);
  if (auto found = by_id_.find(job.id); found != by_id_.end()) EraseLocked(found->second);
  lru_.push_front(Entry{job.id,
                        {std::move(etag), std::make_shared<const std::string>(std::move(body))},
                        Clock::now(),
                        cost});
  by_id_.emplace(lru_.front().id, lru_.begin());
  bytes_ += cost;
  while (bytes_ > max_bytes_) EraseLocked(std::prev(lru_.end()));
}

void JobDocumentCache::Erase(std::string_view id) {
  std::lock_guard<std::mutex> lock(mu_);
  if (auto found = by_id_.find(id); found != by_id_.end()) EraseLocked(found->second);
}

std::size_t JobDocumentCache::bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return bytes_;
}

void JobDocumentCache::EraseLocked(std::list<Entry>::iterator it) {
  bytes_ -= it->cost;
  by_id_.erase(std::string_view(it->id));
  lru_.erase(it);
}

}  // namespace jp::service
