// Pure helpers of the HTTP layer: header parsing, job JSON, problem documents, serve flags.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "service/common/log.h"
#include "service/http/handlers_jobs.h"
#include "service/http/handlers_orders.h"
#include "service/http/http_job_json.h"
#include "service/http/http_message.h"
#include "service/http/problem.h"
#include "service/http/sse_events.h"
#include "service/serve/serve_command.h"

namespace jp::service {
namespace {

using nlohmann::json;

TEST(HttpHelpers, PreferWait) {
  EXPECT_EQ(PreferWaitSeconds("wait=5"), 5);
  EXPECT_EQ(PreferWaitSeconds("respond-async, wait=10"), 10);
  EXPECT_EQ(PreferWaitSeconds(" Wait = 3 ; foo"), 3);
  EXPECT_EQ(PreferWaitSeconds("wait=\"7\""), 7);
  EXPECT_EQ(PreferWaitSeconds("wait=600"), 60);  // capped
  EXPECT_EQ(PreferWaitSeconds("wait=0"), 0);
  EXPECT_EQ(PreferWaitSeconds(""), std::nullopt);
  EXPECT_EQ(PreferWaitSeconds("respond-async"), std::nullopt);
  EXPECT_EQ(PreferWaitSeconds("wait=-1"), std::nullopt);
  EXPECT_EQ(PreferWaitSeconds("wait=1.5"), std::nullopt);
  // A huge number means the most, not "no preference".
  EXPECT_EQ(PreferWaitSeconds("wait=99999999999999"), 60);
  EXPECT_EQ(PreferWaitSeconds("wait=" + std::string(5000, '9')), 60);
  EXPECT_EQ(PreferWaitSeconds("wait=0000000000000000000000007"), 7);
  EXPECT_EQ(PreferWaitSeconds("wait=99999999999999x"), std::nullopt);
}

TEST(HttpHelpers, IdempotencyKey) {
  EXPECT_TRUE(IsValidIdempotencyKey("a"));
  EXPECT_TRUE(IsValidIdempotencyKey("order 42 / retry ~!"));
  EXPECT_TRUE(IsValidIdempotencyKey(std::string(255, 'k')));
  EXPECT_FALSE(IsValidIdempotencyKey(""));
  EXPECT_FALSE(IsValidIdempotencyKey(std::string(256, 'k')));
  EXPECT_FALSE(IsValidIdempotencyKey("tab\there"));
  EXPECT_FALSE(IsValidIdempotencyKey("caf\xc3\xa9"));
}

TEST(HttpHelpers, JsonMediaType) {
  EXPECT_TRUE(IsJsonMediaType("application/json"));
  EXPECT_TRUE(IsJsonMediaType("Application/JSON; charset=utf-8"));
  EXPECT_FALSE(IsJsonMediaType(""));
  EXPECT_FALSE(IsJsonMediaType("text/plain"));
  EXPECT_FALSE(IsJsonMediaType("application/json-patch+json"));
}

TEST(HttpHelpers, IfNoneMatch) {
  EXPECT_TRUE(IfNoneMatchHits("\"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("W/\"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("\"x\", \"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("*", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("\"j1.2\"", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("j1.3", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("", "\"j1.3\""));
}

TEST(HttpHelpers, Query) {
  std::vector<std::pair<std::string, std::string>> q;
  ASSERT_TRUE(ParseQuery("status=queued&limit=5&&page_token=a%2Bb+c&flag", &q));
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(q[0], (std::pair<std::string, std::string>{"status", "queued"}));
  EXPECT_EQ(q[2].second, "a+b c");
  EXPECT_EQ(q[3], (std::pair<std::string, std::string>{"flag", ""}));
  EXPECT_FALSE(ParseQuery("a=%zz", &q));
  EXPECT_FALSE(ParseQuery("a=%4", &q));
}

TEST(HttpHelpers, PathSegmentDecoding) {
  std::string out;
  ASSERT_TRUE(PercentDecodeSegment("j%6A%2f+x", &out));
  EXPECT_EQ(out, "jj/+x");
  EXPECT_FALSE(PercentDecodeSegment("%", &out));
  EXPECT_FALSE(PercentDecodeSegment("a%4", &out));
  EXPECT_FALSE(PercentDecodeSegment("%x1", &out));
}

TEST(HttpHelpers, RequestTargetForms) {
  std::string_view path, query;
  SplitTarget("/v1/jobs?limit=5", &path, &query);
  EXPECT_EQ(path, "/v1/jobs");
  EXPECT_EQ(query, "limit=5");
  SplitTarget("/healthz", &path, &query);
  EXPECT_EQ(path, "/healthz");
  EXPECT_EQ(query, "");
  // Absolute form (RFC 9112 3.2.2): the authority is dropped.
  SplitTarget("http://127.0.0.1:8080/healthz", &path, &query);
  EXPECT_EQ(path, "/healthz");
  EXPECT_EQ(query, "");
  SplitTarget("HTTPS://example.com/v1/jobs?status=queued", &path, &query);
  EXPECT_EQ(path, "/v1/jobs");
  EXPECT_EQ(query, "status=queued");
  SplitTarget("http://example.com", &path, &query);
  EXPECT_EQ(path, "/");
  SplitTarget("http://example.com?x=1", &path, &query);
  EXPECT_EQ(path, "/");
  EXPECT_EQ(query, "x=1");
  // Other forms are left for the router to refuse.
  SplitTarget("*", &path, &query);
  EXPECT_EQ(path, "*");
  SplitTarget("ftp://example.com/healthz", &path, &query);
  EXPECT_EQ(path, "ftp://example.com/healthz");
}

TEST(HttpHelpers, EchoedInputIsTruncated) {
  EXPECT_EQ(Echo("j0123"), "j0123");
  EXPECT_EQ(Echo(std::string(kMaxEcho, 'a')), std::string(kMaxEcho, 'a'));
  std::string long_id(10000, 'x');
  std::string echoed = Echo(long_id);
  EXPECT_EQ(echoed, std::string(kMaxEcho, 'x') + "\xE2\x80\xA6");
  // Never cut a UTF-8 character in two: "é" is 2 bytes, straddling the cut here.
  std::string accents = std::string(kMaxEcho - 1, 'a') + "\xC3\xA9" + "tail";
  EXPECT_EQ(Echo(accents), std::string(kMaxEcho - 1, 'a') + "\xE2\x80\xA6");
  json doc = json::parse(Problem(404, "not-found", "no job with id '" + Echo(long_id) + "'").body);
  EXPECT_LT(doc["detail"].get<std::string>().size(), 200u);
}

TEST(HttpHelpers, Headers) {
  HeaderList h = {{"Content-Type", "application/json"}, {"X-Empty", ""}};
  ASSERT_NE(FindHeader(h, "content-type"), nullptr);
  EXPECT_EQ(*FindHeader(h, "CONTENT-TYPE"), "application/json");
  EXPECT_NE(FindHeader(h, "x-empty"), nullptr);
  EXPECT_EQ(FindHeader(h, "missing"), nullptr);
}

Job SampleJob() {
  Job job;
  job.id = "j0123456789abcdef01234567";
  job.status = JobStatus::kSucceeded;
  job.order_json = R"({"bin":{"size":[1,1,1]},"meta":{"order_id":"inner"},"order_id":"PO-7"})";
  job.order_id = "PO-7";
  job.result_json = R"({"bins":[],"unpacked":[]})";
  job.placed = 3;
  job.total = 4;
  job.attempts = 1;
  job.created_at_ms = 1'797'222'627'123;  // 2026-12-14T04:30:27.123Z
  job.started_at_ms = 1'797'222'627'200;
  job.finished_at_ms = 0;
  job.version = 9;
  return job;
}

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

TEST(HttpHelpers, Timestamps) {
  EXPECT_EQ(FormatTimestampMs(0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(FormatTimestampMs(1'797'222'627'123), "2026-12-14T04:30:27.123Z");
}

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

TEST(HttpHelpers, ProblemDocument) {
  HttpResponse res = Problem(422, "validation", "bad order", {{"/items/0/size/0", "must be > 0"}});
  EXPECT_EQ(res.status, 422);
  EXPECT_EQ(res.content_type, "application/problem+json");
  json doc = json::parse(res.body);
  EXPECT_EQ(doc["type"], "urn:jampacker:problem:validation");
  EXPECT_EQ(doc["status"], 422);
  EXPECT_EQ(doc["detail"], "bad order");
  EXPECT_TRUE(doc["title"].is_string());
  EXPECT_EQ(doc["errors"][0]["pointer"], "/items/0/size/0");
  EXPECT_FALSE(json::parse(Problem(404, "not-found", "x").body).contains("errors"));
  // Invalid UTF-8 echoed from input must not throw.
  EXPECT_NO_THROW(Problem(400, "bad-request", "bad \xff byte"));
}

TEST(ServeFlags, DefaultsMatchTheContract) {
  bool help = true;
  Result<ServerConfig> c = ParseServeFlags({}, &help);
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(help);
  EXPECT_EQ(c->host, "127.0.0.1");
  EXPECT_EQ(c->port, 8080);
  EXPECT_EQ(c->db, "./jampacker.db");
  EXPECT_EQ(c->store, "sqlite");
  EXPECT_EQ(c->io_threads, 2);
  EXPECT_EQ(c->max_body_bytes, 8388608);
  EXPECT_EQ(c->max_units, 200000);
  EXPECT_EQ(c->header_timeout_ms, 10000);
  EXPECT_EQ(c->read_timeout_ms, 30000);
  EXPECT_EQ(c->max_connections, 1024);
  EXPECT_EQ(c->max_connections_per_client, 128);
  EXPECT_EQ(c->job_time_budget_ms, 60000);
  EXPECT_EQ(c->max_queue, 10000);
  EXPECT_EQ(c->grace_ms, 10000);
  EXPECT_EQ(c->sse_heartbeat_ms, 15000);
}

TEST(ServeFlags, ParsesBothForms) {
  bool help = false;
  Result<ServerConfig> c =
      ParseServeFlags({"--port", "0", "--store=memory", "--workers", "3", "--max-body-bytes=1024",
                       "--max-connections-per-client", "7"},
                      &help);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->max_connections_per_client, 7);
  EXPECT_EQ(c->port, 0);
  EXPECT_EQ(c->store, "memory");
  EXPECT_EQ(c->workers, 3);
  EXPECT_EQ(c->max_body_bytes, 1024);
  ASSERT_TRUE(ParseServeFlags({"--port", "1", "--help"}, &help).ok());
  EXPECT_TRUE(help);
}

TEST(ServeFlags, RejectsBadFlags) {
  bool help = false;
  EXPECT_FALSE(ParseServeFlags({"--nope"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--port"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--port", "70000"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--port", "-1"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--workers", "0"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--store", "postgres"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"serve"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--max-connections-per-client", "0"}, &help).ok());
}

}  // namespace
}  // namespace jp::service
