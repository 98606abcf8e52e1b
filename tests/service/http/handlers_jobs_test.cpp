// Conditional GET of a job: If-None-Match against the job's ETag; finished jobs' documents
// served from the cache.
#include "service/http/handlers_jobs.h"

#include <gtest/gtest.h>

#include "service/http/http_job_json.h"
#include "service/store/memory_job_store.h"

namespace jp::service {
namespace {

TEST(HttpHelpers, IfNoneMatch) {
  EXPECT_TRUE(IfNoneMatchHits("\"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("W/\"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("\"x\", \"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("*", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("\"j1.2\"", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("j1.3", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("", "\"j1.3\""));
}

// A finished job's first GET fills the cache; later ones (CachedGetJob, first in HandleGetJob)
// answer from it with the same bytes and ETag, 304 included; unfinished jobs are
// never cached; DELETE erases the entry.
TEST(GetJobCache, ServesFinishedDocumentsWithoutTheStore) {
  MemoryJobStore store;
  JobDocumentCache cache(1 << 20);
  ServerConfig config;
  HandlerContext ctx;
  ctx.store = &store;
  ctx.config = &config;
  ctx.job_cache = &cache;
  NewJob new_job;
  new_job.order_json = "{}";
  const std::string done = store.Create(new_job, 0)->job.id;
  const std::string queued = store.Create(new_job, 0)->job.id;
  ASSERT_TRUE(store.ClaimNext("w", 1000, 1).ok());
  ASSERT_TRUE(store.Finish(done, "w", JobStatus::kSucceeded, "{\"bins\":[]}", "", 2).ok());

  EXPECT_FALSE(CachedGetJob(ctx, done, std::nullopt));
  HttpRequest get;
  HttpResponse first = HandleGetJob(ctx, get, done);
  ASSERT_EQ(first.status, 200);
  EXPECT_EQ(first.body, JobJsonText(*store.Get(done), true));
  EXPECT_EQ(HandleGetJob(ctx, get, queued).status, 200);
  EXPECT_FALSE(CachedGetJob(ctx, queued, std::nullopt));

  std::optional<HttpResponse> cached = CachedGetJob(ctx, done, std::nullopt);
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->status, 200);
  EXPECT_EQ(cached->body, first.body);
  EXPECT_EQ(cached->headers, first.headers);
  const std::string etag = JobEtag(*store.Get(done));
  std::optional<HttpResponse> not_modified = CachedGetJob(ctx, done, "W/" + etag);
  ASSERT_TRUE(not_modified);
  EXPECT_EQ(not_modified->status, 304);
  EXPECT_TRUE(not_modified->body.empty());

  EXPECT_EQ(HandleDeleteJob(ctx, done).status, 204);
  EXPECT_FALSE(CachedGetJob(ctx, done, std::nullopt));
  EXPECT_EQ(HandleGetJob(ctx, get, done).status, 404);
}

}  // namespace
}  // namespace jp::service
