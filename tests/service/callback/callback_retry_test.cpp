#include "service/callback/callback_retry.h"

#include <gtest/gtest.h>

namespace jp::service {
namespace {

constexpr std::int64_t kFinished = 1'700'000'000'000;

TEST(CallbackBackoffMs, DoublesFromTheInitialDelayUpToTheCap) {
  CallbackRetryPolicy policy;  // 1 s, capped at 5 min
  const std::int64_t expected[] = {1000,  2000,   4000,   8000,   16000, 32000,
                                   64000, 128000, 256000, 300000, 300000};
  for (int attempt = 1; attempt <= 11; ++attempt) {
    EXPECT_EQ(CallbackBackoffMs(policy, attempt), expected[attempt - 1]) << attempt;
  }
  EXPECT_EQ(CallbackBackoffMs(policy, 1'000'000), 300000);  // no overflow, however many
  policy.initial_ms = 600'000;                              // above the cap: the initial delay wins
  EXPECT_EQ(CallbackBackoffMs(policy, 3), 600'000);
}

TEST(NextCallbackAttemptMs, JittersInTheUpperHalfOfTheBase) {
  CallbackRetryPolicy policy;
  const std::int64_t now = kFinished + 10;
  EXPECT_EQ(NextCallbackAttemptMs(policy, 3, kFinished, now, 0.0), now + 2000);
  EXPECT_EQ(NextCallbackAttemptMs(policy, 3, kFinished, now, 0.5), now + 3000);
  EXPECT_EQ(NextCallbackAttemptMs(policy, 3, kFinished, now, 0.9999), now + 3999);
  EXPECT_EQ(NextCallbackAttemptMs(policy, 3, kFinished, now, 7.0), now + 4000);  // clamped
}

TEST(NextCallbackAttemptMs, GivesUpPastTheWindow) {
  CallbackRetryPolicy policy;
  policy.window_ms = 10'000;
  EXPECT_EQ(NextCallbackAttemptMs(policy, 1, kFinished, kFinished + 9000, 0.0), kFinished + 9500);
  EXPECT_EQ(NextCallbackAttemptMs(policy, 1, kFinished, kFinished + 9500, 0.0),
            kFinished + 10'000);  // exactly at the end: still inside
  EXPECT_FALSE(NextCallbackAttemptMs(policy, 1, kFinished, kFinished + 9501, 0.0));
  policy.window_ms = 0;  // a single attempt, never retried
  EXPECT_FALSE(NextCallbackAttemptMs(policy, 1, kFinished, kFinished, 0.0));
}

}  // namespace
}  // namespace jp::service
