// What only the SQLite store promises: durability across reopen and crashes, schema versioning,
// and group commit under concurrent Creates.
// Through SqliteJobStore this covers sqlite_db.cpp, sqlite_job_rows.cpp and sqlite_job_schema.cpp
// (migration from version 1, refusal of newer schemas); the shared behaviour is in
// job_store_test.cpp.
#include <atomic>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "service/store/sqlite_job_store.h"
#include "store_test_util.h"

namespace jp::service {
namespace {

using testing_util::MakeNewJob;
using testing_util::ScratchDb;

constexpr std::int64_t kT0 = 1'700'000'000'000;

std::unique_ptr<SqliteJobStore> OpenOrDie(const std::string& path) {
  auto store = SqliteJobStore::Open(path);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? std::move(store).value() : nullptr;
}

std::string QueryText(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
  std::string out;
  if (sqlite3_step(stmt) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return out;
}

TEST(SqliteJobStoreTest, JobsSurviveCloseAndReopen) {
  ScratchDb db;
  std::string id;
  {
    auto store = OpenOrDie(db.path());
    id = store->Create(MakeNewJob(kT0, "{\"x\":1}", "key"), 0)->job.id;
    ASSERT_TRUE(store->ClaimNext("w1", 1000, kT0).ok());
    ASSERT_TRUE(store->Finish(id, "w1", JobStatus::kSucceeded, "{\"plan\":1}", "", kT0 + 5).ok());
  }
  auto store = OpenOrDie(db.path());
  auto job = store->Get(id);
  ASSERT_TRUE(job.ok());
  EXPECT_EQ(job->status, JobStatus::kSucceeded);
  EXPECT_EQ(job->result_json, "{\"plan\":1}");
  EXPECT_EQ(job->idempotency_key, "key");
  auto replay = store->Create(MakeNewJob(kT0, "{\"x\":1}", "key"), 0);
  ASSERT_TRUE(replay.ok());
  EXPECT_FALSE(replay->created);
}

TEST(SqliteJobStoreTest, OpensInWalModeAndRecordsTheSchemaVersion) {
  ScratchDb db;
  OpenOrDie(db.path());
  EXPECT_EQ(QueryText(db.path(), "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(QueryText(db.path(), "PRAGMA user_version"),
            std::to_string(SqliteJobStore::kSchemaVersion));
  EXPECT_EQ(
      QueryText(db.path(),
                "SELECT count(*) FROM sqlite_master WHERE type = 'index' AND name LIKE 'jobs_%'"),
      "4");  // idempotency (per owner), status, created, owner
}

// A database file as version 1 of the schema left it (before kinds, typed columns and events).
void WriteVersion1Database(const std::string& path) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  const char* sql = R"sql(
CREATE TABLE jobs (
  seq INTEGER PRIMARY KEY, id TEXT NOT NULL UNIQUE,
  status TEXT NOT NULL
    CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'canceled')),
  order_json TEXT NOT NULL, idempotency_key TEXT NOT NULL DEFAULT '',
  body_sha256 TEXT NOT NULL DEFAULT '', result_json TEXT NOT NULL DEFAULT '',
  error TEXT NOT NULL DEFAULT '', placed INTEGER NOT NULL DEFAULT 0,
  total INTEGER NOT NULL DEFAULT 0, created_at_ms INTEGER NOT NULL,
  started_at_ms INTEGER NOT NULL DEFAULT 0, finished_at_ms INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0, cancel_requested INTEGER NOT NULL DEFAULT 0,
  lease_owner TEXT NOT NULL DEFAULT '', lease_expires_ms INTEGER NOT NULL DEFAULT 0,
  version INTEGER NOT NULL DEFAULT 1
);
CREATE UNIQUE INDEX jobs_idempotency_key ON jobs (idempotency_key) WHERE idempotency_key <> '';
CREATE INDEX jobs_status_created ON jobs (status, created_at_ms, seq);
CREATE INDEX jobs_created ON jobs (created_at_ms, seq);
INSERT INTO jobs (id, status, order_json, total, created_at_ms, version)
  VALUES ('j000000000000000000000001', 'queued', '{"order_id":"PO-old-1","items":[]}', 6, 1000, 1);
INSERT INTO jobs (id, status, order_json, result_json, placed, total, created_at_ms,
                  started_at_ms, finished_at_ms, attempts, version)
  VALUES ('j000000000000000000000002', 'succeeded',
          '{"planner":"ep-ffd","order_id":"PO-old-2"}', '{"plan":2}', 4, 4, 2000, 2100, 2200, 1, 3);
INSERT INTO jobs (id, status, order_json, total, created_at_ms, started_at_ms, attempts,
                  lease_owner, lease_expires_ms, version)
  VALUES ('j000000000000000000000003', 'running', 'not json at all', 9, 3000, 3100, 1,
          'wold-0', 4000, 2);
PRAGMA user_version = 1;
)sql";
  char* err = nullptr;
  ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_close(db);
}

TEST(SqliteJobStoreTest, AVersion1DatabaseUpgradesInPlaceAndItsJobsStayReadable) {
  ScratchDb db;
  WriteVersion1Database(db.path());
  auto store = OpenOrDie(db.path());
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(QueryText(db.path(), "PRAGMA user_version"), "3");

  Job queued = *store->Get("j000000000000000000000001");
  EXPECT_EQ(queued.owner, "") << "jobs from before keys belong to no key";
  EXPECT_EQ(queued.status, JobStatus::kQueued);
  EXPECT_EQ(queued.kind, JobKind::kPack);
  EXPECT_EQ(queued.order_id, "PO-old-1");
  EXPECT_EQ(queued.planner, "jampack");  // the default planner when the order names none
  EXPECT_EQ(queued.units, 6);
  Job done = *store->Get("j000000000000000000000002");
  EXPECT_EQ(done.status, JobStatus::kSucceeded);
  EXPECT_EQ(done.result_json, "{\"plan\":2}");
  EXPECT_EQ(done.order_id, "PO-old-2");
  EXPECT_EQ(done.planner, "ep-ffd");
  EXPECT_EQ(done.version, 3);
  Job odd = *store->Get("j000000000000000000000003");
  EXPECT_EQ(odd.order_id, "");  // unparsable order: no order_id, and no failed migration
  EXPECT_EQ(odd.lease_owner, "wold-0");

  // Each old job's log starts with its current state, so event streams work for it.
  auto events = store->ReadEvents(done.id, 0, 10);
  ASSERT_TRUE(events.ok()) << events.status().ToString();
  ASSERT_EQ(events->size(), 1u);
  EXPECT_EQ((*events)[0].type, "status");
  EXPECT_NE((*events)[0].payload.find("\"status\":\"succeeded\""), std::string::npos);
  EXPECT_NE((*events)[0].payload.find("\"cancel_requested\":false"), std::string::npos);
  EXPECT_EQ((*events)[0].at_ms, 2200);
  EXPECT_EQ(done.event_seq, 1);

  // And they go on as any job: the stale running one is recovered, the queued one runs.
  EXPECT_EQ(*store->RecoverExpired(5000, 3), 1);
  auto claimed = store->ClaimNext("w1", 1000, 6000);
  ASSERT_TRUE(claimed.ok() && claimed->has_value());
  EXPECT_EQ((*claimed)->id, queued.id);
  EXPECT_EQ(store->ReadEvents(queued.id, 1, 10)->size(), 1u);
  auto page = store->List(std::nullopt, 10, "");
  ASSERT_TRUE(page.ok());
  EXPECT_EQ(page->jobs.size(), 3u);
  EXPECT_EQ(store->List(std::nullopt, 10, "", std::string(""))->jobs.size(), 3u);
  // Version 3's idempotency index is per owner: the same key under two owners is two jobs.
  NewJob a = MakeNewJob(7000, "{}", "k");
  a.owner = "ka";
  NewJob b = a;
  b.owner = "kb";
  EXPECT_TRUE(store->Create(a, 0)->created);
  EXPECT_TRUE(store->Create(b, 0)->created);
  store.reset();
  EXPECT_NE(OpenOrDie(db.path()), nullptr) << "a second open finds version 3 and changes nothing";
}

TEST(SqliteJobStoreTest, TheEventLogSurvivesReopenWithoutGapsOrRepeats) {
  ScratchDb db;
  std::string id;
  {
    auto store = OpenOrDie(db.path());
    id = store->Create(MakeNewJob(kT0), 0)->job.id;
    ASSERT_TRUE(store->ClaimNext("w1", 1000, kT0).ok());
    ASSERT_TRUE(store->Heartbeat(id, "w1", 2, 12, 1000, kT0 + 1).ok());
  }
  auto store = OpenOrDie(db.path());
  ASSERT_TRUE(store->Heartbeat(id, "w1", 5, 12, 1000, kT0 + 2).ok());
  auto events = store->ReadEvents(id, 0, 100);
  ASSERT_TRUE(events.ok());
  ASSERT_EQ(events->size(), 4u);
  for (std::size_t i = 0; i < events->size(); ++i) {
    EXPECT_EQ((*events)[i].seq, static_cast<std::int64_t>(i + 1));
  }
}

// Pending callback deliveries are rows, not memory: a restart resumes them where they were.
TEST(SqliteJobStoreTest, PendingCallbackDeliveriesSurviveReopen) {
  ScratchDb db;
  std::string id;
  {
    auto store = OpenOrDie(db.path());
    NewJob job = MakeNewJob(kT0);
    job.callback_url = "http://wms.example.com/done";
    id = store->Create(job, 0)->job.id;
    ASSERT_TRUE(store->RequestCancel(id, kT0 + 1).ok());
    ASSERT_TRUE(store->ClaimCallback("d1", 100, kT0 + 2)->has_value());
    ASSERT_TRUE(store->RecordCallbackAttempt(id, "d1", "{}", kT0 + 50, kT0 + 3).ok());
  }
  auto store = OpenOrDie(db.path());
  EXPECT_FALSE(store->ClaimCallback("d2", 100, kT0 + 49)->has_value());
  auto resumed = store->ClaimCallback("d2", 100, kT0 + 50);
  ASSERT_TRUE(resumed.ok() && resumed->has_value()) << resumed.status().ToString();
  EXPECT_EQ((*resumed)->job_id, id);
  EXPECT_EQ((*resumed)->url, "http://wms.example.com/done");
  EXPECT_EQ((*resumed)->attempts, 1);
  EXPECT_EQ(
      QueryText(db.path(), "SELECT version FROM schema_versions WHERE component = 'callbacks'"),
      "1");
}

TEST(SqliteJobStoreTest, RefusesADatabaseFromANewerBuild) {
  ScratchDb db;
  OpenOrDie(db.path());
  QueryText(db.path(), "PRAGMA user_version = 99");
  auto store = SqliteJobStore::Open(db.path());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("99"), std::string::npos);
}

TEST(SqliteJobStoreTest, UnopenablePathIsAnError) {
  auto store = SqliteJobStore::Open("/nonexistent-dir/for/sure/jobs.db");
  EXPECT_FALSE(store.ok());
}

// A child process creates jobs, reports each id once Create has returned, then dies without
// closing anything. Every reported job must be in the database afterwards.
TEST(SqliteJobStoreTest, CreatedJobsSurviveAProcessCrash) {
  ScratchDb db;
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    auto store = SqliteJobStore::Open(db.path());
    if (!store.ok()) _exit(3);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        for (int i = 0; i < 25; ++i) {
          auto r = (*store)->Create(MakeNewJob(kT0 + i, "{\"t\":" + std::to_string(t) + "}"), 0);
          if (!r.ok()) _exit(4);
          std::string line = r->job.id + "\n";
          if (write(fds[1], line.data(), line.size()) != static_cast<ssize_t>(line.size()))
            _exit(5);
        }
      });
    }
    for (auto& th : threads) th.join();
    _exit(0);  // no destructors: the store is never closed
  }
  close(fds[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int wstatus = 0;
  waitpid(child, &wstatus, 0);
  ASSERT_TRUE(WIFEXITED(wstatus));
  ASSERT_EQ(WEXITSTATUS(wstatus), 0);

  std::set<std::string> ids;
  for (std::size_t pos = 0, nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1) {
    ids.insert(text.substr(pos, nl - pos));
  }
  ASSERT_EQ(ids.size(), 100u);
  auto store = OpenOrDie(db.path());
  for (const std::string& id : ids) {
    auto job = store->Get(id);
    ASSERT_TRUE(job.ok()) << id << ": " << job.status().ToString();
    EXPECT_EQ(job->status, JobStatus::kQueued);
  }
  EXPECT_EQ(store->Counts()->queued, 100);
}

TEST(SqliteJobStoreTest, ConcurrentCreatesAreGroupCommitted) {
  ScratchDb db;
  auto store = OpenOrDie(db.path());
  constexpr int kThreads = 16, kPerThread = 20;
  std::vector<std::thread> threads;
  std::vector<std::vector<std::string>> ids(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        auto r = store->Create(MakeNewJob(kT0 + i), 0);
        ASSERT_TRUE(r.ok()) << r.status().ToString();
        ids[t].push_back(r->job.id);
      }
    });
  }
  for (auto& th : threads) th.join();
  std::set<std::string> all;
  for (auto& v : ids) all.insert(v.begin(), v.end());
  EXPECT_EQ(all.size(), static_cast<std::size_t>(kThreads * kPerThread));
  EXPECT_EQ(store->Counts()->queued, kThreads * kPerThread);
  EXPECT_LT(store->write_batches(), kThreads * kPerThread) << "no batching happened";
}

// Producers create while workers claim, heartbeat and finish: every write joins the same group
// commits, failing operations (heartbeats on finished jobs) spoil nothing, and no job is lost.
TEST(SqliteJobStoreTest, MixedConcurrentWritesShareCommitsAndLoseNothing) {
  ScratchDb db;
  auto store = OpenOrDie(db.path());
  constexpr int kProducers = 6, kPerProducer = 30, kWorkers = 4;
  constexpr int kJobs = kProducers * kPerProducer;
  std::atomic<int> produced{0}, finished{0}, stale{0};
  std::vector<std::thread> threads;
  for (int p = 0; p < kProducers; ++p) {
    threads.emplace_back([&] {
      for (int i = 0; i < kPerProducer; ++i) {
        ASSERT_TRUE(store->Create(MakeNewJob(kT0 + i), 0).ok());
        ++produced;
      }
    });
  }
  for (int w = 0; w < kWorkers; ++w) {
    threads.emplace_back([&, w] {
      const std::string me = "w" + std::to_string(w);
      while (finished.load() < kJobs) {
        auto claimed = store->ClaimNext(me, 60'000, kT0);
        ASSERT_TRUE(claimed.ok()) << claimed.status().ToString();
        if (!claimed->has_value()) {
          std::this_thread::yield();
          continue;
        }
        const std::string id = (*claimed)->id;
        ASSERT_TRUE(store->Heartbeat(id, me, 6, 12, 60'000, kT0).ok());
        ASSERT_TRUE(store->Finish(id, me, JobStatus::kSucceeded, "{}", "", kT0).ok());
        // A late heartbeat fails on its own without spoiling its batch.
        if (store->Heartbeat(id, me, 12, 12, 60'000, kT0).status().code() ==
            StatusCode::kFailedPrecondition) {
          ++stale;
        }
        ++finished;
      }
    });
  }
  for (auto& th : threads) th.join();
  auto counts = store->Counts();
  EXPECT_EQ(counts->succeeded, kJobs);
  EXPECT_EQ(counts->queued + counts->running, 0);
  EXPECT_EQ(stale.load(), kJobs);
  // 180 creates + 180 x (claim, 2 heartbeats, finish) writes, far fewer commits.
  EXPECT_LT(store->write_batches(), 5 * kJobs);
}

TEST(SqliteJobStoreTest, OneKeyRacedFromManyThreadsCreatesOneJob) {
  ScratchDb db;
  auto store = OpenOrDie(db.path());
  constexpr int kThreads = 12;
  std::vector<std::thread> threads;
  std::vector<CreateResult> results(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      auto r = store->Create(MakeNewJob(kT0, "{\"same\":true}", "race-key"), 0);
      ASSERT_TRUE(r.ok()) << r.status().ToString();
      results[t] = *r;
    });
  }
  for (auto& th : threads) th.join();
  int created = 0;
  for (const CreateResult& r : results) {
    created += r.created;
    EXPECT_EQ(r.job.id, results[0].job.id);
  }
  EXPECT_EQ(created, 1);
}

TEST(SqliteJobStoreTest, QueueLimitHoldsWithinOneBatch) {
  ScratchDb db;
  auto store = OpenOrDie(db.path());
  constexpr int kThreads = 16;
  std::atomic<int> ok{0}, full{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      auto r = store->Create(MakeNewJob(kT0), 5);
      if (r.ok()) ++ok;
      else if (r.status().code() == StatusCode::kResourceExhausted) ++full;
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(ok.load(), 5);
  EXPECT_EQ(full.load(), kThreads - 5);
}

}  // namespace
}  // namespace jp::service
