// What only the SQLite session store promises: sessions and their logs survive reopening, the
// schema is versioned apart from the jobs' (and a newer one is refused), and jobs and sessions
// share one file.
#include "service/store/sqlite_session_store.h"

#include <string>

#include <sqlite3.h>

#include <gtest/gtest.h>

#include "service/store/sqlite_job_store.h"
#include "store_test_util.h"

namespace jp::service {
namespace {

using testing_util::MakeNewJob;
using testing_util::ScratchDb;

constexpr std::int64_t kT0 = 1'700'000'000'000;

std::string QueryText(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
  std::string out;
  if (sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_text(stmt, 0))
    out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return out;
}

TEST(SqliteSessionStoreTest, SessionsAndTheirLogsSurviveCloseAndReopen) {
  ScratchDb db;
  std::string id;
  {
    auto store = SqliteSessionStore::Open(db.path());
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    auto s = (*store)->Create("{\"order\":1}", kT0, 0);
    ASSERT_TRUE(s.ok());
    id = s->id;
    ASSERT_TRUE((*store)->Append(id, {1, "place", "{\"bin\":0}", "key", kT0 + 1}, false).ok());
    ASSERT_TRUE((*store)->Append(id, {2, "close_bin", "{\"bin\":0}", "", kT0 + 2}, true).ok());
  }
  auto reopened = SqliteSessionStore::Open(db.path());
  ASSERT_TRUE(reopened.ok()) << reopened.status().ToString();
  auto got = (*reopened)->Get(id);
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  EXPECT_EQ(got->order_json, "{\"order\":1}");
  EXPECT_EQ(got->state, SessionState::kClosed);
  ASSERT_EQ(got->events.size(), 2u);
  EXPECT_EQ(got->events[0].idempotency_key, "key");
  EXPECT_EQ(got->events[1].type, "close_bin");
}

TEST(SqliteSessionStoreTest, RecordsItsSchemaVersionApartFromTheJobs) {
  ScratchDb db;
  ASSERT_TRUE(SqliteJobStore::Open(db.path()).ok());
  ASSERT_TRUE(SqliteSessionStore::Open(db.path()).ok());
  EXPECT_EQ(QueryText(db.path(),
                      "SELECT version FROM schema_versions WHERE component = "
                      "'sessions'"),
            std::to_string(kSessionSchemaVersion));
  EXPECT_EQ(QueryText(db.path(), "PRAGMA user_version"),
            std::to_string(SqliteJobStore::kSchemaVersion));
  // Opening again migrates nothing and loses nothing.
  ASSERT_TRUE(SqliteSessionStore::Open(db.path()).ok());
  EXPECT_EQ(
      QueryText(db.path(), "SELECT COUNT(*) FROM schema_versions WHERE component = 'sessions'"),
      "1");
}

TEST(SqliteSessionStoreTest, JobsAndSessionsShareOneFile) {
  ScratchDb db;
  auto jobs = SqliteJobStore::Open(db.path());
  auto sessions = SqliteSessionStore::Open(db.path());
  ASSERT_TRUE(jobs.ok() && sessions.ok());
  auto job = (*jobs)->Create(MakeNewJob(kT0), 0);
  auto session = (*sessions)->Create("{}", kT0, 0);
  ASSERT_TRUE(job.ok() && session.ok());
  EXPECT_TRUE((*jobs)->Get(job->job.id).ok());
  EXPECT_TRUE((*sessions)->Get(session->id).ok());
}

// A database from before owners (sessions schema 1) upgrades in place; its sessions belong to
// no key.
TEST(SqliteSessionStoreTest, AVersion1DatabaseUpgradesAndItsSessionsHaveNoOwner) {
  ScratchDb db;
  auto conn = SqliteConnection::Open(db.path());
  ASSERT_TRUE(conn.ok());
  ASSERT_TRUE((*conn)
                  ->Exec(R"sql(
CREATE TABLE schema_versions (component TEXT PRIMARY KEY, version INTEGER NOT NULL);
CREATE TABLE sessions (
  seq INTEGER PRIMARY KEY, id TEXT NOT NULL UNIQUE,
  state TEXT NOT NULL CHECK (state IN ('open', 'closed')), order_json TEXT NOT NULL,
  created_at_ms INTEGER NOT NULL, updated_at_ms INTEGER NOT NULL, last_seq INTEGER NOT NULL DEFAULT 0);
CREATE INDEX sessions_state ON sessions (state);
CREATE TABLE session_events (
  session_seq INTEGER NOT NULL, seq INTEGER NOT NULL,
  type TEXT NOT NULL CHECK (type IN ('place', 'close_bin')), payload TEXT NOT NULL,
  idempotency_key TEXT NOT NULL DEFAULT '', at INTEGER NOT NULL,
  PRIMARY KEY (session_seq, seq)) WITHOUT ROWID;
INSERT INTO sessions (id, state, order_json, created_at_ms, updated_at_ms)
  VALUES ('sold', 'open', '{"old":1}', 5, 5);
INSERT INTO schema_versions VALUES ('sessions', 1);
)sql")
                  .ok());
  conn->reset();
  auto store = SqliteSessionStore::Open(db.path());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_EQ(
      QueryText(db.path(), "SELECT version FROM schema_versions WHERE component = 'sessions'"),
      "2");
  auto old = (*store)->Get("sold");
  ASSERT_TRUE(old.ok()) << old.status().ToString();
  EXPECT_EQ(old->order_json, "{\"old\":1}");
  EXPECT_EQ(old->owner, "");
  auto made = (*store)->Create("{}", kT0, 0, "k1");
  ASSERT_TRUE(made.ok());
  EXPECT_EQ(*(*store)->OwnerOf(made->id), "k1");
}

TEST(SqliteSessionStoreTest, RefusesADatabaseFromANewerBuild) {
  ScratchDb db;
  ASSERT_TRUE(SqliteSessionStore::Open(db.path()).ok());
  QueryText(db.path(), "UPDATE schema_versions SET version = 99 WHERE component = 'sessions'");
  auto store = SqliteSessionStore::Open(db.path());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("99"), std::string::npos);
}

TEST(SqliteSessionStoreTest, UnopenablePathIsAnError) {
  EXPECT_FALSE(SqliteSessionStore::Open("/nonexistent-dir/for/sure/jobs.db").ok());
}

}  // namespace
}  // namespace jp::service
