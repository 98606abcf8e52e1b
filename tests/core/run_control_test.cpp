// RunControl: cancellation, the time budget and the work budget (Params::max_candidates).
#include "core/run_control.h"

#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/optimize.h"

namespace jp {
namespace {

TEST(RunControl, CancelAndDeadlineStopThePlanner) {
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}});
  b.AddItem({"a", {10, 10, 10}, 5000, 0, Rotation::kAny});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Params cancel{.progress = [](std::int64_t placed, std::int64_t) { return placed < 100; }};
  EXPECT_EQ(Optimize(*in, cancel).status().code(), StatusCode::kCancelled);
  Params late{.time_budget = std::chrono::milliseconds(1),
              .progress = [](std::int64_t, std::int64_t) {
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
                return true;
              }};
  EXPECT_EQ(Optimize(*in, late).status().code(), StatusCode::kDeadlineExceeded);
}

TEST(RunControl, WorkBudgetCountsTheFirstPassAndRefusesBeyondIt) {
  Params params{.max_candidates = 2};
  RunControl control(params, 10);
  control.CountCandidate();  // the first pass is counted, never refused
  EXPECT_TRUE(control.TakeCandidate());
  EXPECT_FALSE(control.TakeCandidate());
  EXPECT_FALSE(control.TakeCandidate());
}

TEST(RunControl, NoWorkBudgetMeansNoRefusal) {
  Params params;
  RunControl control(params, 10);
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(control.TakeCandidate());
}

TEST(RunControl, TickReportsAboutEveryPercentAndAtTheEnd) {
  std::vector<std::int64_t> reported;
  Params params{.progress = [&](std::int64_t placed, std::int64_t total) {
    EXPECT_EQ(total, 1000);
    reported.push_back(placed);
    return true;
  }};
  RunControl control(params, 1000);
  for (std::int64_t placed = 0; placed <= 1000; ++placed) ASSERT_TRUE(control.Tick(placed).ok());
  ASSERT_EQ(reported.size(), 101u);  // 0, 10, ..., 1000
  EXPECT_EQ(reported[1], 10);
  EXPECT_EQ(reported.back(), 1000);
  // Poll always asks, even between two reports.
  ASSERT_TRUE(control.Poll(3).ok());
  ASSERT_TRUE(control.Poll(4).ok());
  EXPECT_EQ(reported.size(), 103u);
}

TEST(RunControl, UnlimitedTimeBudgetNeverExpires) {
  Params params;
  RunControl control(params, 5);
  EXPECT_TRUE(control.Tick(0).ok());
  EXPECT_EQ(control.threads(), 1);
}

TEST(RunControl, OffersOnlyStrictlyBetterPlans) {
  std::vector<std::size_t> received;  // bins of each plan new_solution received
  Params params{.new_solution = [&](const Solution& s) { received.push_back(s.bins.size()); }};
  RunControl control(params, 0, [](std::vector<PackedBin> bins) -> Result<Solution> {
    Solution s;
    s.bins = std::move(bins);
    return s;
  });
  control.Offer(std::vector<PackedBin>(2));
  control.Offer(std::vector<PackedBin>(1));
  control.Offer(std::vector<PackedBin>(2));  // worse
  control.Offer(std::vector<PackedBin>(1));  // equal, not better
  EXPECT_EQ(received, (std::vector<std::size_t>{2, 1}));
}

}  // namespace
}  // namespace jp
