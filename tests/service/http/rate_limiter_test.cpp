// Token buckets on a FakeEnv clock (no sleeps): the burst, the refill rate, the Retry-After
// rounding, independent keys and a clock that steps back. Covers rate_limiter.cpp.
#include "service/http/rate_limiter.h"

#include <chrono>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

using std::chrono::milliseconds;

TEST(TokenBucketTest, ABurstGoesThenTokensComeBackAtTheRate) {
  TokenBucket bucket(10, 3, 0);  // 10 a second: one per 100 ms, 3 at once
  EXPECT_EQ(bucket.Take(0), 0);
  EXPECT_EQ(bucket.Take(0), 0);
  EXPECT_EQ(bucket.Take(0), 0);
  EXPECT_EQ(bucket.Take(0), 100) << "empty: the next token is 100 ms away";
  EXPECT_EQ(bucket.Take(40), 60) << "a refused request takes nothing";
  EXPECT_EQ(bucket.Take(100), 0);
  EXPECT_EQ(bucket.Take(100), 100);
  // A long pause refills only up to the burst.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bucket.Take(60'000), 0) << i;
  EXPECT_GT(bucket.Take(60'000), 0);
}

TEST(TokenBucketTest, AClockSteppingBackRefillsNothingAndResumesFromThere) {
  TokenBucket bucket(1, 1, 10'000);
  EXPECT_EQ(bucket.Take(10'000), 0);
  EXPECT_EQ(bucket.Take(5'000), 1000) << "earlier than the last reading: no refill, no debt";
  EXPECT_EQ(bucket.Take(6'000), 0) << "refill counts from the new reading";
}

TEST(TokenBucketTest, SlowRatesWaitLong) {
  TokenBucket bucket(0.5, 1, 0);  // one every 2 s
  EXPECT_EQ(bucket.Take(0), 0);
  EXPECT_EQ(bucket.Take(0), 2000);
  EXPECT_EQ(bucket.Take(1999), 1);
  EXPECT_EQ(bucket.Take(2000), 0);
}

TEST(RateLimiterTest, RetryAfterIsInWholeSecondsRoundedUpPerKey) {
  FakeEnv env(1'000'000);
  RateLimiter limiter(2, 2, env);  // one token per 500 ms
  EXPECT_EQ(limiter.RetryAfterSeconds("ka"), 0);
  EXPECT_EQ(limiter.RetryAfterSeconds("ka"), 0);
  EXPECT_EQ(limiter.RetryAfterSeconds("ka"), 1) << "500 ms away rounds up to 1 s";
  EXPECT_EQ(limiter.RetryAfterSeconds("kb"), 0) << "another key has its own bucket";
  env.Advance(milliseconds(499));
  EXPECT_EQ(limiter.RetryAfterSeconds("ka"), 1) << "1 ms away is still 1 s, never 0";
  env.Advance(milliseconds(1));
  EXPECT_EQ(limiter.RetryAfterSeconds("ka"), 0);

  RateLimiter slow(0.25, 1, env);  // one every 4 s
  EXPECT_EQ(slow.RetryAfterSeconds("k"), 0);
  EXPECT_EQ(slow.RetryAfterSeconds("k"), 4);
  env.Advance(milliseconds(2500));
  EXPECT_EQ(slow.RetryAfterSeconds("k"), 2) << "1.5 s rounds up to 2";
}

TEST(RateLimiterTest, SustainedLoadGetsExactlyTheRate) {
  FakeEnv env(0);
  RateLimiter limiter(50, 100, env);
  int admitted = 0;
  // 10 s of requests every 5 ms (200 a second): the burst, then 50 a second.
  for (int t = 0; t < 2000; ++t) {
    admitted += limiter.RetryAfterSeconds("k") == 0;
    env.Advance(milliseconds(5));
  }
  EXPECT_EQ(admitted, 100 + 50 * 10 - 1);  // the last refill lands at 10 s, after the last try
}

}  // namespace
}  // namespace jp::service
