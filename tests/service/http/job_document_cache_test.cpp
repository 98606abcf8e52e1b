#include "service/http/job_document_cache.h"

#include <string>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

Job Finished(const std::string& id, JobStatus status = JobStatus::kSucceeded) {
  Job job;
  job.id = id;
  job.status = status;
  return job;
}

// What an entry of `body_bytes` costs for the ids and ETags below ("jN", "\"jN.3\"").
std::size_t Cost(std::size_t body_bytes) {
  return 2 + 6 + body_bytes + JobDocumentCache::kEntryOverhead;
}

TEST(JobDocumentCache, KeepsFinishedDocumentsOnly) {
  JobDocumentCache cache(1 << 20);
  cache.Insert(Finished("j1"), "\"j1.3\"", "{\"id\":\"j1\"}");
  cache.Insert(Finished("j2", JobStatus::kRunning), "\"j2.3\"", "{}");
  cache.Insert(Finished("j3", JobStatus::kQueued), "\"j3.3\"", "{}");
  cache.Insert(Finished("j4", JobStatus::kCanceled), "\"j4.3\"", "{}");
  std::optional<JobDocumentCache::Document> hit = cache.Find("j1");
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->etag, "\"j1.3\"");
  EXPECT_EQ(*hit->body, "{\"id\":\"j1\"}");
  EXPECT_TRUE(cache.Contains("j1"));
  EXPECT_FALSE(cache.Contains("j2"));
  EXPECT_FALSE(cache.Find("j2"));
  EXPECT_FALSE(cache.Find("j3"));
  EXPECT_TRUE(cache.Find("j4"));
  EXPECT_FALSE(cache.Find("nope"));
  cache.Erase("j1");
  EXPECT_FALSE(cache.Find("j1"));
  EXPECT_EQ(cache.bytes(), Cost(2));
}

// The bound holds: the least recently used entries go first, and a document bigger than an
// eighth of the bound is never kept.
TEST(JobDocumentCache, IsBoundedInBytesLeastRecentlyUsedFirst) {
  const std::size_t bound = 8 * Cost(100);
  JobDocumentCache cache(bound);
  for (int i = 0; i < 8; ++i) {
    cache.Insert(Finished("j" + std::to_string(i)), "\"j" + std::to_string(i) + ".3\"",
                 std::string(100, 'x'));
  }
  EXPECT_EQ(cache.bytes(), bound);
  ASSERT_TRUE(cache.Find("j0"));  // now the most recently used
  cache.Insert(Finished("j8"), "\"j8.3\"", std::string(100, 'x'));
  EXPECT_LE(cache.bytes(), bound);
  EXPECT_TRUE(cache.Find("j0"));
  EXPECT_FALSE(cache.Find("j1"));  // the least recently used went
  EXPECT_TRUE(cache.Find("j8"));
  cache.Insert(Finished("j9"), "\"j9.3\"", std::string(Cost(100) + 1, 'x'));
  EXPECT_FALSE(cache.Find("j9"));
  EXPECT_LE(cache.bytes(), bound);
  // Inserting again replaces, it does not count twice.
  const std::size_t before = cache.bytes();
  cache.Insert(Finished("j8"), "\"j8.3\"", std::string(100, 'x'));
  EXPECT_EQ(cache.bytes(), before);
}

// Entries older than their freshness are dropped at the next lookup (so another replica's
// DELETE is seen); with a freshness of zero nothing is ever served.
TEST(JobDocumentCache, StaleEntriesAreReadAgain) {
  JobDocumentCache cache(1 << 20, std::chrono::milliseconds(0));
  cache.Insert(Finished("j1"), "\"j1.3\"", "{}");
  EXPECT_FALSE(cache.Contains("j1"));
  EXPECT_FALSE(cache.Find("j1"));
  EXPECT_EQ(cache.bytes(), 0u);
}

}  // namespace
}  // namespace jp::service
