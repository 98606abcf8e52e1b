#include "service/http/metrics.h"

#include <memory>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

bool Contains(const std::string& text, const std::string& line) {
  return text.find(line + "\n") != std::string::npos;
}

TEST(Metrics, CountsByRouteMethodAndStatus) {
  auto m = std::make_unique<Metrics>();
  m->RecordRequest(RouteId::kGetJob, "GET", 200, 0.002);
  m->RecordRequest(RouteId::kGetJob, "GET", 200, 0.003);
  m->RecordRequest(RouteId::kGetJob, "GET", 304, 0.001);
  m->RecordRequest(RouteId::kNone, "BREW", 404, 0.0001);
  std::string text = m->Render({});
  EXPECT_TRUE(Contains(
      text, R"(jampacker_http_requests_total{route="/v1/jobs/{id}",method="GET",status="200"} 2)"));
  EXPECT_TRUE(Contains(
      text, R"(jampacker_http_requests_total{route="/v1/jobs/{id}",method="GET",status="304"} 1)"));
  EXPECT_TRUE(Contains(
      text, R"(jampacker_http_requests_total{route="unmatched",method="other",status="404"} 1)"));
  EXPECT_TRUE(Contains(text, "# TYPE jampacker_http_requests_total counter"));
}

TEST(Metrics, HistogramIsCumulativeWithSumAndCount) {
  auto m = std::make_unique<Metrics>();
  m->RecordRequest(RouteId::kCreateOrder, "POST", 202, 0.0005);
  m->RecordRequest(RouteId::kCreateOrder, "POST", 202, 0.02);
  m->RecordRequest(RouteId::kCreateOrder, "POST", 200, 100);  // beyond the last bucket
  std::string text = m->Render({});
  const std::string b = "jampacker_http_request_duration_seconds_bucket{route=\"/v1/orders\",";
  EXPECT_TRUE(Contains(text, b + "le=\"0.001\"} 1"));
  EXPECT_TRUE(Contains(text, b + "le=\"0.01\"} 1"));
  EXPECT_TRUE(Contains(text, b + "le=\"0.025\"} 2"));
  EXPECT_TRUE(Contains(text, b + "le=\"60\"} 2"));
  EXPECT_TRUE(Contains(text, b + "le=\"+Inf\"} 3"));
  EXPECT_TRUE(
      Contains(text, "jampacker_http_request_duration_seconds_count{route=\"/v1/orders\"} 3"));
  EXPECT_TRUE(
      Contains(text, "jampacker_http_request_duration_seconds_sum{route=\"/v1/orders\"} 100.0205"));
  EXPECT_TRUE(Contains(text, "# TYPE jampacker_http_request_duration_seconds histogram"));
}

TEST(Metrics, GaugesFromStoreAndWorkers) {
  auto m = std::make_unique<Metrics>();
  MetricsGauges g;
  g.jobs = JobCounts{3, 1, 7, 2, 1};
  g.workers_busy = 1;
  g.workers_total = 4;
  std::string text = m->Render(g);
  EXPECT_TRUE(Contains(text, R"(jampacker_jobs{state="queued"} 3)"));
  EXPECT_TRUE(Contains(text, R"(jampacker_jobs{state="running"} 1)"));
  EXPECT_TRUE(Contains(text, R"(jampacker_jobs{state="succeeded"} 7)"));
  EXPECT_TRUE(Contains(text, R"(jampacker_jobs{state="failed"} 2)"));
  EXPECT_TRUE(Contains(text, R"(jampacker_jobs{state="canceled"} 1)"));
  EXPECT_TRUE(Contains(text, "jampacker_queue_depth 3"));
  EXPECT_TRUE(Contains(text, "jampacker_workers_busy 1"));
  EXPECT_TRUE(Contains(text, "jampacker_workers_total 4"));
  EXPECT_TRUE(Contains(text, "# TYPE jampacker_jobs gauge"));
}

// Every line is a comment (# HELP/# TYPE) or `name{labels} value` of the 0.0.4 text format.
TEST(Metrics, EveryLineIsWellFormed) {
  auto m = std::make_unique<Metrics>();
  m->RecordRequest(RouteId::kListJobs, "GET", 400, 0.01);
  m->RecordRequest(RouteId::kJobEvents, "GET", 200, 3.5);
  MetricsGauges g;
  g.jobs = JobCounts{};
  std::string text = m->Render(g);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const std::regex sample(R"re([a-z_]+(\{[a-z_]+="[^"\n]*"(,[a-z_]+="[^"\n]*")*\})? [0-9.e+-]+)re");
  const std::regex comment(R"re(# (HELP|TYPE) [a-z_]+ .+)re");
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_TRUE(std::regex_match(line, sample) || std::regex_match(line, comment)) << line;
  }
}

TEST(Metrics, StoreFailureOmitsJobGauges) {
  auto m = std::make_unique<Metrics>();
  std::string text = m->Render({});
  EXPECT_EQ(text.find("jampacker_jobs{"), std::string::npos);
  EXPECT_TRUE(Contains(text, "jampacker_workers_total 0"));
}

}  // namespace
}  // namespace jp::service
