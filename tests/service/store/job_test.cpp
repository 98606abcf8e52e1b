// Job kinds and statuses by name, and the "status" event payload.
#include "service/store/job.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace jp::service {
namespace {

TEST(Job, StatusNamesRoundTrip) {
  for (JobStatus s : {JobStatus::kQueued, JobStatus::kRunning, JobStatus::kSucceeded,
                      JobStatus::kFailed, JobStatus::kCanceled}) {
    EXPECT_EQ(ParseJobStatus(JobStatusName(s)), s);
  }
  EXPECT_STREQ(JobStatusName(JobStatus::kCanceled), "canceled");
  EXPECT_EQ(ParseJobStatus("Queued"), std::nullopt);
  EXPECT_EQ(ParseJobStatus(""), std::nullopt);
}

TEST(Job, KindNamesRoundTrip) {
  EXPECT_STREQ(JobKindName(JobKind::kPack), "pack");
  EXPECT_STREQ(JobKindName(JobKind::kExecute), "execute");
  EXPECT_EQ(ParseJobKind("pack"), JobKind::kPack);
  EXPECT_EQ(ParseJobKind("execute"), JobKind::kExecute);
  EXPECT_EQ(ParseJobKind("robot"), std::nullopt);
}

TEST(Job, OnlyEndStatesAreFinished) {
  EXPECT_FALSE(IsFinished(JobStatus::kQueued));
  EXPECT_FALSE(IsFinished(JobStatus::kRunning));
  EXPECT_TRUE(IsFinished(JobStatus::kSucceeded));
  EXPECT_TRUE(IsFinished(JobStatus::kFailed));
  EXPECT_TRUE(IsFinished(JobStatus::kCanceled));
}

TEST(Job, StatusEventPayloadHoldsTheMutableState) {
  Job job;
  job.status = JobStatus::kRunning;
  job.placed = 3;
  job.total = 8;
  job.attempts = 2;
  job.started_at_ms = 1000;
  job.error = "bad \xff byte";  // invalid UTF-8 is replaced, never thrown on
  job.cancel_requested = true;
  job.version = 7;
  nlohmann::json payload = nlohmann::json::parse(StatusEventPayload(job));
  EXPECT_EQ(payload["status"], "running");
  EXPECT_EQ(payload["placed"], 3);
  EXPECT_EQ(payload["total"], 8);
  EXPECT_EQ(payload["attempts"], 2);
  EXPECT_EQ(payload["started_at_ms"], 1000);
  EXPECT_EQ(payload["finished_at_ms"], 0);
  EXPECT_TRUE(payload["error"].is_string());
  EXPECT_EQ(payload["cancel_requested"], true);
  EXPECT_EQ(payload["version"], 7);
  EXPECT_EQ(payload.size(), 9u);
}

}  // namespace
}  // namespace jp::service
