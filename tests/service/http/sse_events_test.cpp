// Server-sent events: one logged job event as an SSE frame, and Last-Event-ID.
#include "service/http/sse_events.h"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "service/store/job.h"
#include "tests/service/http/sample_job_test_util.h"

namespace jp::service {
namespace {

using nlohmann::json;

TEST(HttpHelpers, StatusEvent) {
  Job job = SampleJob();
  Job running = job;
  running.status = JobStatus::kRunning;
  running.placed = 1;
  running.version = 5;
  JobEvent logged{7, "status", StatusEventPayload(running), 0};
  std::string event = FormatEvent(job, logged);  // the job now holds the state as of seq 7
  EXPECT_EQ(job.status, JobStatus::kRunning);
  EXPECT_EQ(job.placed, 1);
  const std::string prefix = "id: 7\nevent: status\ndata: ";
  ASSERT_EQ(event.substr(0, prefix.size()), prefix);
  ASSERT_EQ(event.substr(event.size() - 2), "\n\n");
  json data = json::parse(event.substr(prefix.size(), event.size() - prefix.size() - 2));
  EXPECT_EQ(data["id"], job.id);
  EXPECT_EQ(data["kind"], "pack");
  EXPECT_EQ(data["status"], "running");
  EXPECT_EQ(data["order_id"], "PO-7");
  EXPECT_FALSE(data.contains("result"));
  EXPECT_EQ(FormatEvent(job, {8, "plan", R"({"bins":2})", 0}),
            "id: 8\nevent: plan\ndata: {\"bins\":2}\n\n");
  EXPECT_EQ(ParseLastEventId("12"), 12);
  EXPECT_EQ(ParseLastEventId(""), std::nullopt);
  EXPECT_EQ(ParseLastEventId("x"), std::nullopt);
}

}  // namespace
}  // namespace jp::service
