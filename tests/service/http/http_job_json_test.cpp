// The job resource as JSON and its ETag.
#include "service/http/http_job_json.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/service/http/sample_job_test_util.h"

namespace jp::service {
namespace {

using nlohmann::json;

TEST(HttpHelpers, JobJson) {
  Job job = SampleJob();
  json doc = json::parse(JobJsonText(job, true));
  EXPECT_EQ(doc["id"], job.id);
  EXPECT_EQ(doc["status"], "succeeded");
  EXPECT_EQ(doc["order_id"], "PO-7");
  EXPECT_EQ(doc["progress"], (json{{"placed", 3}, {"total", 4}}));
  EXPECT_EQ(doc["attempts"], 1);
  EXPECT_EQ(doc["created_at"], "2026-12-14T04:30:27.123Z");
  EXPECT_EQ(doc["started_at"], "2026-12-14T04:30:27.200Z");
  EXPECT_TRUE(doc["finished_at"].is_null());
  EXPECT_EQ(doc["result"], json::parse(job.result_json));
  EXPECT_FALSE(doc.contains("error"));
  EXPECT_FALSE(json::parse(JobJsonText(job, false)).contains("result"));

  job.status = JobStatus::kFailed;
  job.error = "time budget exceeded";
  doc = json::parse(JobJsonText(job, true));
  EXPECT_EQ(doc["error"], "time budget exceeded");
  EXPECT_FALSE(doc.contains("result"));
  EXPECT_EQ(JobEtag(job), "\"j0123456789abcdef01234567.9\"");
}

}  // namespace
}  // namespace jp::service
