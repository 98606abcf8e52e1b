// Helpers shared by the store tests: a unique scratch database path (SQLite) or schema
// (PostgreSQL), and NewJob builders.
#pragma once

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "service/store/job_store.h"
#include "service/store/postgres_db.h"

namespace jp::service::testing_util {

// A fresh path under the gtest temp dir; the destructor removes the database and its WAL files.
class ScratchDb {
 public:
  ScratchDb() {
    static std::atomic<int> counter{0};
    path_ = ::testing::TempDir() + "jp_store_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter++) + ".db";
    Remove();
  }
  ~ScratchDb() { Remove(); }
  const std::string& path() const { return path_; }

 private:
  void Remove() {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::remove((path_ + suffix).c_str());
  }
  std::string path_;
};

// The PostgreSQL test database: JP_TEST_POSTGRES_URL (scripts/pg.sh sets it; scripts/test.sh
// runs the tests under it). Without it the PostgreSQL cases are skipped, saying why.
inline std::string PostgresTestUrl() {
  const char* url = std::getenv("JP_TEST_POSTGRES_URL");
  return url ? url : "";
}
inline std::string PostgresSkipReason() {
  return PostgresTestUrl().empty()
             ? "JP_TEST_POSTGRES_URL is not set: no PostgreSQL to test against (run the tests "
               "under scripts/pg.sh run ..., as scripts/test.sh does)"
             : "";
}

// A fresh schema in the test database; url() makes it the connection's search_path (and names
// the connections after it, so a test can find its own in pg_stat_activity). Dropped, with
// everything in it, by the destructor.
class ScratchSchema {
 public:
  ScratchSchema() {
    if (PostgresTestUrl().empty()) return;
    static std::atomic<int> counter{0};
    name_ = "jp_t" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    const std::string base = PostgresTestUrl();
    url_ = base + (base.find('?') == std::string::npos ? "?" : "&") + "options=-csearch_path%3D" +
           name_ + "&application_name=" + name_;
    Admin("DROP SCHEMA IF EXISTS " + name_ + " CASCADE; CREATE SCHEMA " + name_);
  }
  ~ScratchSchema() {
    if (!name_.empty()) Admin("DROP SCHEMA IF EXISTS " + name_ + " CASCADE");
  }
  const std::string& url() const { return url_; }
  const std::string& name() const { return name_; }
  // Runs `sql` on a connection of its own to the test database.
  static void Admin(const std::string& sql) {
    auto conn = PgConnection::Open(PostgresTestUrl());
    ASSERT_TRUE(conn.ok()) << conn.status().ToString();
    Status s = (*conn)->Exec(sql);
    ASSERT_TRUE(s.ok()) << s.ToString();
  }

 private:
  std::string name_, url_;
};

// Why a typed store suite's `Factory` cannot run here ("" when it can): the PostgreSQL
// factories say so without a database, the others never do.
template <typename Factory>
std::string SkipReason() {
  if constexpr (requires { Factory::SkipReason(); }) {
    return Factory::SkipReason();
  } else {
    return "";
  }
}

// The factories of a typed store suite over `Interface`: the memory twin, SQLite on a scratch
// file and PostgreSQL in a scratch schema (skipped without a database); named for gtest by
// StoreNames.
template <typename Interface, typename Memory>
struct MemoryFactoryOf {
  static constexpr const char* kName = "Memory";
  std::unique_ptr<Interface> Make() { return std::make_unique<Memory>(); }
};

template <typename Interface, typename Sqlite>
struct SqliteFactoryOf {
  static constexpr const char* kName = "Sqlite";
  ScratchDb db;
  std::unique_ptr<Interface> Make() {
    auto store = Sqlite::Open(db.path());
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    return std::move(store).value();
  }
};

template <typename Interface, typename Postgres, typename Memory>
struct PostgresFactoryOf {
  static constexpr const char* kName = "Postgres";
  static std::string SkipReason() { return PostgresSkipReason(); }
  ScratchSchema schema;
  std::unique_ptr<Interface> Make() {
    auto store = Postgres::Open(schema.url());
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    if (!store.ok()) return std::make_unique<Memory>();  // the test has failed already
    return std::move(store).value();
  }
};

struct StoreNames {
  template <typename Factory>
  static std::string GetName(int) {
    return Factory::kName;
  }
};

inline NewJob MakeNewJob(std::int64_t now_ms, const std::string& body = "{\"order_id\":\"PO-1\"}",
                         const std::string& key = "") {
  NewJob j;
  j.order_json = body;
  j.idempotency_key = key;
  j.body_sha256 = "sha-of-" + body;  // the store compares digests, it never computes them
  j.total = 12;
  j.now_ms = now_ms;
  return j;
}

}  // namespace jp::service::testing_util
