// Finished jobs' documents as GET /v1/jobs/{id} serves them, kept in memory so that an I/O
// thread answers the busiest route without a store round trip (docs/benchmarks.md "HTTP"),
// through HandleRoute like any request (so whatever it checks first still applies).
// A finished job's document never changes: its version (the ETag) stays, and callback events
// do not bump it. Entries are bounded in bytes (least recently used go first; a document
// larger than an eighth of the bound is not kept) and trusted for kFresh: a DELETE here
// erases its entry at once, one through another replica sharing the store is seen within that
// time. Thread-safe.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "service/store/job.h"

namespace jp::service {

class JobDocumentCache {
 public:
  static constexpr std::chrono::milliseconds kFresh{1000};
  // Bytes an entry costs beyond its id, ETag and body (list and map nodes, the shared string).
  static constexpr std::size_t kEntryOverhead = 160;

  struct Document {
    std::string etag;
    std::shared_ptr<const std::string> body;
  };

  explicit JobDocumentCache(std::size_t max_bytes, std::chrono::milliseconds fresh_for = kFresh)
      : max_bytes_(max_bytes), fresh_for_(fresh_for) {}

  // The document of job `id`, when cached and fresh.
  std::optional<Document> Find(std::string_view id);
  // Whether Find would find it now (no copy, the LRU order unchanged).
  bool Contains(std::string_view id) const;
  // Keeps `job`'s document `body` (with its plan); ignored unless the job is finished.
  void Insert(const Job& job, std::string etag, std::string body);
  void Erase(std::string_view id);

  std::size_t bytes() const;
  std::size_t max_bytes() const { return max_bytes_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Entry {
    std::string id;
    Document document;
    Clock::time_point stored;
    std::size_t cost = 0;
  };
  void EraseLocked(std::list<Entry>::iterator it);

  const std::size_t max_bytes_;
  const std::chrono::milliseconds fresh_for_;
  mutable std::mutex mu_;
  std::list<Entry> lru_;  // most recently used first
  std::unordered_map<std::string_view, std::list<Entry>::iterator> by_id_;  // views of Entry::id
  std::size_t bytes_ = 0;
};

}  // namespace jp::service
