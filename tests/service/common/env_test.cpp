#include "service/common/env.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

using namespace std::chrono_literals;

TEST(Env, TheRealClockIsUnixMilliseconds) {
  const std::int64_t now = RealEnv().NowMs();
  EXPECT_GT(now, 1'700'000'000'000);  // after 2023-11
  EXPECT_LT(now, 4'102'444'800'000);  // before 2100
}

TEST(Env, RandomHexHasTwoDigitsPerByteAndDoesNotRepeat) {
  std::set<std::string> seen;
  for (int i = 0; i < 1000; ++i) {
    std::string hex = RandomHex(RealEnv(), 8);
    ASSERT_EQ(hex.size(), 16u);
    ASSERT_EQ(hex.find_first_not_of("0123456789abcdef"), std::string::npos) << hex;
    seen.insert(hex);
  }
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_EQ(RandomHex(RealEnv(), 0), "");
}

TEST(Env, AFakeClockMovesOnlyWhenTold) {
  FakeEnv env(1'000);
  EXPECT_EQ(env.NowMs(), 1'000);
  env.Advance(250ms);
  EXPECT_EQ(env.NowMs(), 1'250);
  env.SleepFor(10s);  // sleeping on a fake clock advances it instead of blocking
  EXPECT_EQ(env.NowMs(), 11'250);
}

}  // namespace
}  // namespace jp::service
