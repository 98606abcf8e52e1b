#include "service/http/connection_limits.h"

#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

using Admit = ConnectionLimits::Admit;

TEST(ConnectionLimits, CapsEachClient) {
  ConnectionLimits limits(100, 3);
  std::vector<ConnectionLimits::Slot> a(3);
  for (auto& slot : a) EXPECT_EQ(limits.TryAdmit("10.0.0.1", &slot), Admit::kOk);
  ConnectionLimits::Slot extra;
  EXPECT_EQ(limits.TryAdmit("10.0.0.1", &extra), Admit::kClientFull);
  EXPECT_FALSE(extra.held());
  // Another address is counted on its own.
  EXPECT_EQ(limits.TryAdmit("10.0.0.2", &extra), Admit::kOk);
  EXPECT_EQ(limits.of_client("10.0.0.1"), 3);
  EXPECT_EQ(limits.of_client("10.0.0.2"), 1);
  EXPECT_EQ(limits.total(), 4);
  // A closed connection frees its place.
  a.pop_back();
  EXPECT_EQ(limits.of_client("10.0.0.1"), 2);
  ConnectionLimits::Slot again;
  EXPECT_EQ(limits.TryAdmit("10.0.0.1", &again), Admit::kOk);
}

TEST(ConnectionLimits, ReserveIsOnlyForClientsWithAtMostOneConnection) {
  ConnectionLimits limits(48, 100);  // reserve: 48 / 16 = 3
  ASSERT_EQ(limits.reserve(), 3);
  std::vector<ConnectionLimits::Slot> slots(48);
  for (auto& slot : slots) ASSERT_EQ(limits.TryAdmit("attacker", &slot), Admit::kOk);
  ConnectionLimits::Slot s;
  EXPECT_EQ(limits.TryAdmit("attacker", &s), Admit::kServerFull);
  ConnectionLimits::Slot health1, health2, health3, other, third;
  EXPECT_EQ(limits.TryAdmit("health-checker", &health1), Admit::kOk);
  // One more while the first may not be seen closed yet; not a third.
  EXPECT_EQ(limits.TryAdmit("health-checker", &health2), Admit::kOk);
  EXPECT_EQ(limits.TryAdmit("health-checker", &health3), Admit::kServerFull);
  EXPECT_EQ(limits.TryAdmit("other", &other), Admit::kOk);
  EXPECT_EQ(limits.TryAdmit("third", &third), Admit::kServerFull);  // reserve used up
  EXPECT_EQ(limits.total(), 51);
}

TEST(ConnectionLimits, NearLimitAboveThreeQuarters) {
  ConnectionLimits limits(8, 8);
  std::vector<ConnectionLimits::Slot> slots(7);
  for (int i = 0; i < 6; ++i) ASSERT_EQ(limits.TryAdmit("c", &slots[i]), Admit::kOk);
  EXPECT_FALSE(limits.NearLimit());  // 6 of 8: exactly 3/4
  ASSERT_EQ(limits.TryAdmit("c", &slots[6]), Admit::kOk);
  EXPECT_TRUE(limits.NearLimit());
  slots.clear();
  EXPECT_EQ(limits.total(), 0);
  EXPECT_FALSE(limits.NearLimit());
}

TEST(ConnectionLimits, SheddingStopsAtThreeQuarters) {
  ConnectionLimits limits(8, 8);
  std::vector<ConnectionLimits::Slot> slots(8);
  for (auto& slot : slots) ASSERT_EQ(limits.TryAdmit("c", &slot), Admit::kOk);
  int shed = 0;
  for (auto& slot : slots) shed += slot.ReleaseIfNearLimit() ? 1 : 0;
  EXPECT_EQ(shed, 2);  // 8 -> 6 of 8
  EXPECT_EQ(limits.total(), 6);
  EXPECT_FALSE(slots[0].held());
  EXPECT_TRUE(slots[7].held());
  EXPECT_FALSE(slots[0].ReleaseIfNearLimit());  // already released
}

TEST(ConnectionLimits, SlotsMove) {
  ConnectionLimits limits(4, 4);
  ConnectionLimits::Slot a;
  ASSERT_EQ(limits.TryAdmit("c", &a), Admit::kOk);
  ConnectionLimits::Slot b = std::move(a);
  EXPECT_FALSE(a.held());
  EXPECT_TRUE(b.held());
  EXPECT_EQ(limits.total(), 1);
  ConnectionLimits::Slot c;
  ASSERT_EQ(limits.TryAdmit("d", &c), Admit::kOk);
  b = std::move(c);  // b's old connection is released
  EXPECT_EQ(limits.total(), 1);
  EXPECT_EQ(limits.of_client("c"), 0);
  b = ConnectionLimits::Slot();
  EXPECT_EQ(limits.total(), 0);
}

TEST(ConnectionLimits, CountsStayExactUnderConcurrency) {
  ConnectionLimits limits(1000, 50);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&limits, t] {
      std::string client = "client-" + std::to_string(t % 2);
      for (int i = 0; i < 2000; ++i) {
        ConnectionLimits::Slot slot;
        Admit admit = limits.TryAdmit(client, &slot);
        EXPECT_NE(admit, Admit::kServerFull);
        EXPECT_LE(limits.of_client(client), 50);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(limits.total(), 0);
  EXPECT_EQ(limits.of_client("client-0"), 0);
}

TEST(ConnectionLimits, FileLimitIsRaisedToTheHardLimit) {
  std::int64_t soft = RaiseFileLimit();
  EXPECT_GT(soft, 0);
  EXPECT_EQ(RaiseFileLimit(), soft);  // already at the hard limit
}

}  // namespace
}  // namespace jp::service
