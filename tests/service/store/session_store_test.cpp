// One suite, run against every SessionStore implementation (memory, SQLite, PostgreSQL when
// JP_TEST_POSTGRES_URL is set): they must behave identically.
// Covers session_store.cpp (the validating front) and memory_session_store.cpp; the SQLite-only
// promises are in sqlite_session_store_test.cpp.
#include "service/store/session_store.h"

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "service/store/memory_session_store.h"
#include "service/store/postgres_session_store.h"
#include "service/store/sqlite_session_store.h"
#include "store_test_util.h"

namespace jp::service {
namespace {

using testing_util::ScratchDb;

constexpr std::int64_t kT0 = 1'700'000'000'000;

using MemoryFactory = testing_util::MemoryFactoryOf<SessionStore, MemorySessionStore>;
using SqliteFactory = testing_util::SqliteFactoryOf<SessionStore, SqliteSessionStore>;
using PostgresFactory =
    testing_util::PostgresFactoryOf<SessionStore, PostgresSessionStore, MemorySessionStore>;

SessionEvent Place(std::int64_t seq, const std::string& key = "") {
  return {seq, "place", "{\"bin\":0,\"n\":" + std::to_string(seq) + "}", key, kT0 + seq};
}

template <typename Factory>
class SessionStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string why = testing_util::SkipReason<Factory>(); !why.empty()) GTEST_SKIP() << why;
    store_ = factory_.Make();
  }
  SessionRecord CreateOne(std::int64_t max_open = 0) {
    auto r = store_->Create("{\"bin\":{}}", kT0, max_open);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() ? *r : SessionRecord{};
  }
  Factory factory_;
  std::unique_ptr<SessionStore> store_;
};

using Stores = ::testing::Types<MemoryFactory, SqliteFactory, PostgresFactory>;
using testing_util::StoreNames;
TYPED_TEST_SUITE(SessionStoreTest, Stores, StoreNames);

TYPED_TEST(SessionStoreTest, CreateThenGetReturnsTheOpenSessionWithNoEvents) {
  SessionRecord created = this->CreateOne();
  EXPECT_EQ(created.id.size(), 33u);
  EXPECT_EQ(created.id[0], 's');
  auto got = this->store_->Get(created.id);
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  EXPECT_EQ(got->state, SessionState::kOpen);
  EXPECT_EQ(got->order_json, "{\"bin\":{}}");
  EXPECT_EQ(got->created_at_ms, kT0);
  EXPECT_TRUE(got->events.empty());
  EXPECT_EQ(got->last_seq(), 0);
}

TYPED_TEST(SessionStoreTest, ASessionKeepsItsOwner) {
  auto mine = this->store_->Create("{}", kT0, 0, "k1");
  ASSERT_TRUE(mine.ok()) << mine.status().ToString();
  EXPECT_EQ(mine->owner, "k1");
  EXPECT_EQ(this->store_->Get(mine->id)->owner, "k1");
  EXPECT_EQ(*this->store_->OwnerOf(mine->id), "k1");
  SessionRecord keyless = this->CreateOne();
  EXPECT_EQ(*this->store_->OwnerOf(keyless.id), "");
  EXPECT_EQ(this->store_->OwnerOf("s00").status().code(), StatusCode::kNotFound);
  ASSERT_TRUE(this->store_->Delete(mine->id).ok());
  EXPECT_EQ(this->store_->OwnerOf(mine->id).status().code(), StatusCode::kNotFound);
}

TYPED_TEST(SessionStoreTest, UnknownIdIsNotFound) {
  EXPECT_EQ(this->store_->Get("s00").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Append("s00", Place(1), false).code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Close("s00", kT0).code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Delete("s00").code(), StatusCode::kNotFound);
}

TYPED_TEST(SessionStoreTest, EventsComeBackInOrderWithTheirKeys) {
  SessionRecord s = this->CreateOne();
  ASSERT_TRUE(this->store_->Append(s.id, Place(1, "k1"), false).ok());
  ASSERT_TRUE(this->store_->Append(s.id, {2, "close_bin", "{\"bin\":0}", "", kT0 + 2}, false).ok());
  ASSERT_TRUE(this->store_->Append(s.id, Place(3), false).ok());
  auto got = this->store_->Get(s.id);
  ASSERT_TRUE(got.ok());
  ASSERT_EQ(got->events.size(), 3u);
  EXPECT_EQ(got->events[0].idempotency_key, "k1");
  EXPECT_EQ(got->events[0].payload, "{\"bin\":0,\"n\":1}");
  EXPECT_EQ(got->events[1].type, "close_bin");
  EXPECT_EQ(got->events[2].seq, 3);
  EXPECT_EQ(got->updated_at_ms, kT0 + 3);
}

TYPED_TEST(SessionStoreTest, AnAppendOutOfSequenceChangesNothing) {
  SessionRecord s = this->CreateOne();
  ASSERT_TRUE(this->store_->Append(s.id, Place(1), false).ok());
  // A second writer that also saw event 0 loses: its seq 1 is taken.
  EXPECT_EQ(this->store_->Append(s.id, Place(1), false).code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(this->store_->Append(s.id, Place(3), false).code(), StatusCode::kAlreadyExists);
  auto got = this->store_->Get(s.id);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->events.size(), 1u);
}

TYPED_TEST(SessionStoreTest, AppendRefusesBadEvents) {
  SessionRecord s = this->CreateOne();
  EXPECT_EQ(this->store_->Append(s.id, Place(0), false).code(), StatusCode::kInvalidArgument);
  SessionEvent odd = Place(1);
  odd.type = "dance";
  EXPECT_EQ(this->store_->Append(s.id, odd, false).code(), StatusCode::kInvalidArgument);
  SessionEvent big = Place(1);
  big.payload.assign(kMaxSessionEventPayloadBytes + 1, 'x');
  EXPECT_EQ(this->store_->Append(s.id, big, false).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->Create("", kT0, 0).status().code(), StatusCode::kInvalidArgument);
}

TYPED_TEST(SessionStoreTest, AppendWithCloseClosesAndAClosedSessionTakesNoEvents) {
  SessionRecord s = this->CreateOne();
  ASSERT_TRUE(this->store_->Append(s.id, Place(1), true).ok());
  auto got = this->store_->Get(s.id);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->state, SessionState::kClosed);
  EXPECT_EQ(got->events.size(), 1u);
  EXPECT_EQ(this->store_->Append(s.id, Place(2), false).code(), StatusCode::kFailedPrecondition);
  EXPECT_TRUE(this->store_->Close(s.id, kT0).ok());  // a no-op, not an error
}

TYPED_TEST(SessionStoreTest, TheOpenCapCountsOnlyOpenSessions) {
  SessionRecord a = this->CreateOne(2);
  this->CreateOne(2);
  auto third = this->store_->Create("{}", kT0, 2);
  EXPECT_EQ(third.status().code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(*this->store_->CountOpen(), 2);
  ASSERT_TRUE(this->store_->Close(a.id, kT0 + 1).ok());
  EXPECT_EQ(*this->store_->CountOpen(), 1);
  EXPECT_TRUE(this->store_->Create("{}", kT0, 2).ok());
}

TYPED_TEST(SessionStoreTest, DeleteRemovesTheSessionAndItsLog) {
  SessionRecord s = this->CreateOne();
  ASSERT_TRUE(this->store_->Append(s.id, Place(1), false).ok());
  ASSERT_TRUE(this->store_->Delete(s.id).ok());
  EXPECT_EQ(this->store_->Get(s.id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Delete(s.id).code(), StatusCode::kNotFound);
  // Another session's log is untouched.
  SessionRecord t = this->CreateOne();
  ASSERT_TRUE(this->store_->Append(t.id, Place(1), false).ok());
  EXPECT_EQ(this->store_->Get(t.id)->events.size(), 1u);
}

TYPED_TEST(SessionStoreTest, ConcurrentAppendsOfOneSeqLetExactlyOneWin) {
  SessionRecord s = this->CreateOne();
  std::atomic<int> wins{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      if (this->store_->Append(s.id, Place(1), false).ok()) ++wins;
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(wins.load(), 1);
  EXPECT_EQ(this->store_->Get(s.id)->events.size(), 1u);
}

}  // namespace
}  // namespace jp::service
