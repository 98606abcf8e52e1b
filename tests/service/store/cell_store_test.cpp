// One suite, run against every CellStore implementation (memory, SQLite, PostgreSQL when
// JP_TEST_POSTGRES_URL is set): cells, offsets, paging, and live
// observations (await, post, replay, conflict, the wait's wake-up, deadline and cancel). Covers
// cell_store.cpp, memory_cell_store.cpp and sqlite_cell_store.cpp; the SQLite-only promises
// (durability, schema version) are at the end.
#include "service/store/cell_store.h"

#include <atomic>
#include <cmath>
#include <memory>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "service/store/memory_cell_store.h"
#include "service/store/postgres_cell_store.h"
#include "service/store/sqlite_cell_store.h"
#include "service/store/sqlite_db.h"
#include "store_test_util.h"

namespace jp::service {
namespace {

using testing_util::ScratchDb;
using Clock = std::chrono::steady_clock;

constexpr std::int64_t kT0 = 1'700'000'000'000;

using MemoryFactory = testing_util::MemoryFactoryOf<CellStore, MemoryCellStore>;
using SqliteFactory = testing_util::SqliteFactoryOf<CellStore, SqliteCellStore>;
using PostgresFactory =
    testing_util::PostgresFactoryOf<CellStore, PostgresCellStore, MemoryCellStore>;

template <typename Factory>
class CellStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string why = testing_util::SkipReason<Factory>(); !why.empty()) GTEST_SKIP() << why;
    store_ = factory_.Make();
  }
  Factory factory_;
  std::unique_ptr<CellStore> store_;
};

using Stores = ::testing::Types<MemoryFactory, SqliteFactory, PostgresFactory>;
using testing_util::StoreNames;
TYPED_TEST_SUITE(CellStoreTest, Stores, StoreNames);

TYPED_TEST(CellStoreTest, CreateGetAndAnUnknownId) {
  Result<CellRecord> made = this->store_->Create("{\"version\":1}", kT0);
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  EXPECT_EQ(made->id.size(), 33u);
  EXPECT_EQ(made->id[0], 'c');
  Result<CellRecord> got = this->store_->Get(made->id);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->cell_json, "{\"version\":1}");
  EXPECT_EQ(got->created_at_ms, kT0);
  EXPECT_EQ(got->offset.executions, 0);
  EXPECT_EQ(this->store_->Get("cnope").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Create("", kT0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->Create(std::string(kMaxCellJsonBytes + 1, 'x'), kT0).status().code(),
            StatusCode::kInvalidArgument);
}

TYPED_TEST(CellStoreTest, OffsetsArePersistedPerCell) {
  const std::string a = this->store_->Create("{}", kT0)->id;
  const std::string b = this->store_->Create("{}", kT0)->id;
  ASSERT_TRUE(this->store_->SetOffset(a, {0.001, -0.002, 0.0005, 0.01, 0, 0}, kT0 + 5).ok());
  ASSERT_TRUE(this->store_->SetOffset(a, {0.002, -0.003, 0, 0.02, 0, 0}, kT0 + 9).ok());
  Result<CellRecord> got = this->store_->Get(a);
  EXPECT_DOUBLE_EQ(got->offset.x, 0.002);
  EXPECT_DOUBLE_EQ(got->offset.y, -0.003);
  EXPECT_DOUBLE_EQ(got->offset.yaw, 0.02);
  EXPECT_EQ(got->offset.updated_at_ms, kT0 + 9);
  EXPECT_EQ(got->offset.executions, 2);
  EXPECT_EQ(this->store_->Get(b)->offset.executions, 0);
  EXPECT_EQ(this->store_->SetOffset("cnope", {}, kT0).code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->SetOffset(a, {NAN, 0, 0, 0, 0, 0}, kT0).code(),
            StatusCode::kInvalidArgument);
}

// Delete removes the cell from Get, OwnerOf, SetOffset and List; its neighbours stay.
TYPED_TEST(CellStoreTest, DeleteRemovesTheCellOnly) {
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) ids.push_back(this->store_->Create("{}", kT0 + i, "k")->id);
  ASSERT_TRUE(this->store_->Delete(ids[1]).ok());
  EXPECT_EQ(this->store_->Get(ids[1]).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->OwnerOf(ids[1]).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->SetOffset(ids[1], {}, kT0).code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Delete(ids[1]).code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Delete("cnope").code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Delete("").code(), StatusCode::kNotFound);
  EXPECT_TRUE(this->store_->Get(ids[0]).ok());
  std::vector<std::string> listed;
  std::string token;
  for (int page = 0; page < 5; ++page) {
    Result<CellPage> p = this->store_->List(1, token, std::string("k"));
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    for (const CellRecord& r : p->cells) listed.push_back(r.id);
    token = p->next_page_token;
    if (token.empty()) break;
  }
  EXPECT_EQ(listed, (std::vector<std::string>{ids[2], ids[0]}));
}

TYPED_TEST(CellStoreTest, ListPagesNewestFirstWithoutGapsOrRepeats) {
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(this->store_->Create("{}", kT0 + i / 2)->id);
  std::vector<std::string> seen;
  std::string token;
  for (int page = 0; page < 10; ++page) {
    Result<CellPage> p = this->store_->List(2, token);
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    for (const CellRecord& r : p->cells) seen.push_back(r.id);
    token = p->next_page_token;
    if (token.empty()) break;
  }
  EXPECT_EQ(seen, std::vector<std::string>(ids.rbegin(), ids.rend()));
  EXPECT_EQ(this->store_->List(0, "").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->List(2, "zz").status().code(), StatusCode::kInvalidArgument);
}

TYPED_TEST(CellStoreTest, CellsKeepTheirOwnerAndListFiltersByOwnerAcrossPages) {
  std::vector<std::string> mine;
  for (int i = 0; i < 7; ++i) {
    const std::string owner = i % 3 == 0 ? "kother" : "kmine";
    Result<CellRecord> made = this->store_->Create("{}", kT0 + i / 2, owner);
    ASSERT_TRUE(made.ok()) << made.status().ToString();
    EXPECT_EQ(made->owner, owner);
    EXPECT_EQ(this->store_->Get(made->id)->owner, owner);
    EXPECT_EQ(*this->store_->OwnerOf(made->id), owner);
    if (owner == "kmine") mine.push_back(made->id);
  }
  const std::string keyless = this->store_->Create("{}", kT0 + 9)->id;
  EXPECT_EQ(*this->store_->OwnerOf(keyless), "");
  EXPECT_EQ(this->store_->OwnerOf("cnope").status().code(), StatusCode::kNotFound);
  std::vector<std::string> seen;
  std::string token;
  for (int page = 0; page < 10; ++page) {
    Result<CellPage> p = this->store_->List(2, token, std::string("kmine"));
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    for (const CellRecord& r : p->cells) {
      EXPECT_EQ(r.owner, "kmine");
      seen.push_back(r.id);
    }
    token = p->next_page_token;
    if (token.empty()) break;
  }
  EXPECT_EQ(seen, std::vector<std::string>(mine.rbegin(), mine.rend()));
  EXPECT_EQ(this->store_->List(100, "")->cells.size(), 8u) << "nullopt: everyone's";
  EXPECT_TRUE(this->store_->List(10, "", std::string("knobody"))->cells.empty());
}

TYPED_TEST(CellStoreTest, AnObservationMustBeAwaited) {
  const ObservationKey key{"j1", 0, 3, 1};
  EXPECT_EQ(this->store_->Post(key, "{}", kT0).status().code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(this->store_->Pending("j1").ok());
  EXPECT_FALSE(this->store_->Pending("j1")->has_value());
  ASSERT_TRUE(this->store_->Await(key, kT0).ok());
  Result<std::optional<ObservationKey>> pending = this->store_->Pending("j1");
  ASSERT_TRUE(pending.ok() && pending->has_value());
  EXPECT_EQ((*pending)->step, 3);
  EXPECT_EQ((*pending)->attempt, 1);
  EXPECT_FALSE(this->store_->Pending("j2")->has_value());
  EXPECT_EQ(*this->store_->Post(key, "{\"x\":1}", kT0), ObservationPosted::kAccepted);
  EXPECT_EQ(*this->store_->Post(key, "{\"x\":1}", kT0), ObservationPosted::kReplayed);
  EXPECT_EQ(this->store_->Post(key, "{\"x\":2}", kT0).status().code(), StatusCode::kAlreadyExists);
  EXPECT_FALSE(this->store_->Pending("j1")->has_value());
  // Awaiting it again (a restarted wait) keeps the answer.
  ASSERT_TRUE(this->store_->Await(key, kT0).ok());
  Result<std::string> pose =
      this->store_->WaitObservation(key, Clock::now(), std::chrono::milliseconds(1), {});
  ASSERT_TRUE(pose.ok());
  EXPECT_EQ(*pose, "{\"x\":1}");
  ASSERT_TRUE(this->store_->DeleteObservations("j1").ok());
  EXPECT_EQ(this->store_->Post(key, "{\"x\":1}", kT0).status().code(),
            StatusCode::kFailedPrecondition);
}

// Kept answers: the first one under a key wins; per execution; forgotten with the
// execution's observations.
TYPED_TEST(CellStoreTest, ObservationAnswersAreKeptOncePerKey) {
  CellStore& store = *this->store_;
  EXPECT_FALSE(store.KeptObservationAnswer("j1", "k")->has_value());
  Result<ObservationAnswer> first = store.KeepObservationAnswer("j1", "k", {"aa", 202, "{}"}, kT0);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_EQ(first->status, 202);
  Result<ObservationAnswer> second =
      store.KeepObservationAnswer("j1", "k", {"bb", 200, "{\"x\":1}"}, kT0);
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->body_sha256, "aa");
  EXPECT_EQ(second->status, 202);
  EXPECT_EQ(second->body, "{}");
  ASSERT_TRUE(store.KeepObservationAnswer("j2", "k", {"bb", 200, "[]"}, kT0).ok());
  EXPECT_EQ((*store.KeptObservationAnswer("j2", "k"))->body, "[]");
  EXPECT_EQ(store.KeepObservationAnswer("j1", "", {"aa", 202, "{}"}, kT0).status().code(),
            StatusCode::kInvalidArgument);
  ASSERT_TRUE(store.DeleteObservations("j1").ok());
  EXPECT_FALSE(store.KeptObservationAnswer("j1", "k")->has_value());
  EXPECT_TRUE(store.KeptObservationAnswer("j2", "k")->has_value());
}

TYPED_TEST(CellStoreTest, AWaiterIsWokenByThePost) {
  const ObservationKey key{"j7", 1, 0, 0};
  ASSERT_TRUE(this->store_->Await(key, kT0).ok());
  std::atomic<bool> waiting{false};
  std::thread cell([&] {
    while (!waiting) std::this_thread::yield();
    EXPECT_TRUE(this->store_->Post(key, "{\"y\":2}", kT0).ok());
  });
  waiting = true;
  // A long poll and a far deadline: only the post's notification (or, for a waiter that read
  // before it, the re-read) can end this wait in time; the test asserts the answer, not a time.
  Result<std::string> pose = this->store_->WaitObservation(
      key, Clock::now() + std::chrono::minutes(5), std::chrono::minutes(1), {});
  cell.join();
  ASSERT_TRUE(pose.ok()) << pose.status().ToString();
  EXPECT_EQ(*pose, "{\"y\":2}");
}

TYPED_TEST(CellStoreTest, AWaitEndsAtItsDeadlineOrWhenStopped) {
  const ObservationKey key{"j8", 0, 0, 0};
  EXPECT_EQ(this->store_->WaitObservation(key, Clock::now(), std::chrono::milliseconds(1), {})
                .status()
                .code(),
            StatusCode::kNotFound);  // never awaited
  ASSERT_TRUE(this->store_->Await(key, kT0).ok());
  Result<std::string> late = this->store_->WaitObservation(
      key, Clock::now() + std::chrono::milliseconds(20), std::chrono::milliseconds(5), {});
  EXPECT_EQ(late.status().code(), StatusCode::kDeadlineExceeded);
  EXPECT_NE(late.status().message().find("bin 0 step 0 attempt 0"), std::string::npos);
  int polls = 0;
  Result<std::string> stopped =
      this->store_->WaitObservation(key, Clock::now() + std::chrono::minutes(5),
                                    std::chrono::milliseconds(1), [&] { return ++polls == 3; });
  EXPECT_EQ(stopped.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(polls, 3);
}

TEST(SqliteCellStoreTest, CellsAndObservationsSurviveReopening) {
  ScratchDb db;
  std::string id;
  {
    auto store = SqliteCellStore::Open(db.path());
    ASSERT_TRUE(store.ok());
    id = (*store)->Create("{\"name\":\"a\"}", kT0)->id;
    ASSERT_TRUE((*store)->SetOffset(id, {0.001, 0, 0, 0, 0, 0}, kT0).ok());
    ASSERT_TRUE((*store)->Await({"j1", 0, 0, 0}, kT0).ok());
    ASSERT_TRUE((*store)->KeepObservationAnswer("j1", "k", {"aa", 202, "{}"}, kT0).ok());
  }
  auto store = SqliteCellStore::Open(db.path());
  ASSERT_TRUE(store.ok());
  EXPECT_DOUBLE_EQ((*store)->Get(id)->offset.x, 0.001);
  EXPECT_TRUE((*store)->Pending("j1")->has_value());
  EXPECT_EQ((*(*store)->KeptObservationAnswer("j1", "k"))->status, 202);
}

TEST(SqliteCellStoreTest, ADeleteSurvivesReopening) {
  ScratchDb db;
  std::string id;
  {
    auto store = SqliteCellStore::Open(db.path());
    ASSERT_TRUE(store.ok());
    id = (*store)->Create("{}", kT0)->id;
    ASSERT_TRUE((*store)->Delete(id).ok());
  }
  auto store = SqliteCellStore::Open(db.path());
  ASSERT_TRUE(store.ok());
  EXPECT_EQ((*store)->Get(id).status().code(), StatusCode::kNotFound);
}

// A database from before owners (cells schema 1) upgrades in place; its cells belong to no key.
TEST(SqliteCellStoreTest, AVersion1DatabaseUpgradesAndItsCellsHaveNoOwner) {
  ScratchDb db;
  {
    auto conn = SqliteConnection::Open(db.path());
    ASSERT_TRUE(conn.ok());
    ASSERT_TRUE((*conn)
                    ->Exec(R"sql(
CREATE TABLE schema_versions (component TEXT PRIMARY KEY, version INTEGER NOT NULL);
CREATE TABLE cells (
  seq INTEGER PRIMARY KEY, id TEXT NOT NULL UNIQUE, cell_json TEXT NOT NULL,
  created_at_ms INTEGER NOT NULL, offset_x REAL NOT NULL DEFAULT 0,
  offset_y REAL NOT NULL DEFAULT 0, offset_z REAL NOT NULL DEFAULT 0,
  offset_yaw REAL NOT NULL DEFAULT 0, offset_updated_at_ms INTEGER NOT NULL DEFAULT 0,
  executions INTEGER NOT NULL DEFAULT 0);
CREATE INDEX cells_created ON cells (created_at_ms, seq);
CREATE TABLE observations (
  execution_id TEXT NOT NULL, bin INTEGER NOT NULL, step INTEGER NOT NULL,
  attempt INTEGER NOT NULL, pose_json TEXT NOT NULL DEFAULT '', awaited_at_ms INTEGER NOT NULL,
  received_at_ms INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY (execution_id, bin, step, attempt)) WITHOUT ROWID;
INSERT INTO cells (id, cell_json, created_at_ms, offset_x) VALUES ('cold', '{"old":1}', 5, 0.5);
INSERT INTO schema_versions VALUES ('cells', 1);
)sql")
                    .ok());
  }
  auto store = SqliteCellStore::Open(db.path());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  Result<CellRecord> old = (*store)->Get("cold");
  ASSERT_TRUE(old.ok()) << old.status().ToString();
  EXPECT_EQ(old->owner, "");
  EXPECT_DOUBLE_EQ(old->offset.x, 0.5);
  EXPECT_EQ((*store)->List(10, "", std::string(""))->cells.size(), 1u);
  EXPECT_TRUE((*store)->Create("{}", kT0, "k1").ok());
  EXPECT_EQ((*store)->List(10, "", std::string("k1"))->cells.size(), 1u);
}

TEST(SqliteCellStoreTest, RefusesANewerSchema) {
  ScratchDb db;
  { ASSERT_TRUE(SqliteCellStore::Open(db.path()).ok()); }
  {
    auto conn = SqliteConnection::Open(db.path());
    ASSERT_TRUE(conn.ok());
    ASSERT_TRUE(
        (*conn)->Exec("UPDATE schema_versions SET version = 99 WHERE component = 'cells'").ok());
  }
  Result<std::unique_ptr<SqliteCellStore>> store = SqliteCellStore::Open(db.path());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace jp::service
