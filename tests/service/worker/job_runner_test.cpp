// RunJob end to end on real orders: parse, plan, check, write.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "service/worker/job_runner.h"

namespace jp::service {
namespace {

std::string SmallOrder() {
  return R"({"order_id":"PO-7","bin":{"size":[100,100,100]},"items":[
    {"sku":"A","size":[50,50,50],"quantity":6},{"sku":"B","size":[100,100,50],"quantity":1}]})";
}

// ~`units` small boxes: long enough to run into a short time budget or to be canceled.
std::string BigOrder(int units) {
  return R"({"order_id":"PO-big","bin":{"size":[1200,1000,1000]},"items":[)"
         R"({"sku":"S","size":[30,20,10],"quantity":)" +
         std::to_string(units / 2) +
         R"(},)"
         R"({"sku":"T","size":[25,15,10],"quantity":)" +
         std::to_string(units - units / 2) + "}]}";
}

TEST(JobRunnerTest, PlansACheckedOrderAndReportsProgress) {
  std::int64_t last_placed = -1, last_total = -1;
  Result<std::string> plan = RunJob(SmallOrder(), {}, [&](std::int64_t placed, std::int64_t total) {
    last_placed = placed;
    last_total = total;
    return true;
  });
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  nlohmann::json doc = nlohmann::json::parse(*plan);
  EXPECT_TRUE(doc.contains("bins"));
  EXPECT_FALSE(doc["bins"].empty());
  EXPECT_EQ(last_total, 7);
  EXPECT_EQ(last_placed, 7);
}

TEST(JobRunnerTest, WorksWithoutAProgressCallback) {
  EXPECT_TRUE(RunJob(SmallOrder(), {}, nullptr).ok());
}

TEST(JobRunnerTest, InvalidOrderIsInvalidArgumentNamingTheField) {
  Result<std::string> r =
      RunJob(R"({"bin":{"size":[100,100,100]},"items":[{"sku":"A","size":[0,1,1]}]})", {}, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("/items/0/size"), std::string::npos) << r.status().message();
  EXPECT_EQ(RunJob("not json", {}, nullptr).status().code(), StatusCode::kInvalidArgument);
}

TEST(JobRunnerTest, MaxUnitsLimitsTheOrder) {
  RunOptions options;
  options.max_units = 3;
  Result<std::string> r = RunJob(SmallOrder(), options, nullptr);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().ToString();
}

TEST(JobRunnerTest, ReturningFalseFromProgressCancels) {
  Result<std::string> r =
      RunJob(BigOrder(2000), {}, [](std::int64_t placed, std::int64_t) { return placed < 100; });
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(r.status().message(), "canceled");
}

TEST(JobRunnerTest, TimeBudgetExhaustionSaysHowFarItGot) {
  RunOptions options;
  options.time_budget = std::chrono::milliseconds(50);
  Result<std::string> r = RunJob(BigOrder(100'000), options, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kDeadlineExceeded);
  EXPECT_NE(r.status().message().find("time budget of 50 ms exhausted after"), std::string::npos)
      << r.status().message();
}

}  // namespace
}  // namespace jp::service
