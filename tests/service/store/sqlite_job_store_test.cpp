// What only the SQLite store promises: durability across reopen and crashes, schema versioning,
// and group commit under concurrent Creates.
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
  if (sqlite3_step(stmt) == SQLITE_ROW) out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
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
  EXPECT_EQ(QueryText(db.path(), "PRAGMA user_version"), std::to_string(SqliteJobStore::kSchemaVersion));
  EXPECT_EQ(QueryText(db.path(), "SELECT count(*) FROM sqlite_master WHERE type = 'index' AND name LIKE 'jobs_%'"),
            "3");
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
          if (write(fds[1], line.data(), line.size()) != static_cast<ssize_t>(line.size())) _exit(5);
        }
      });
    }
    for (auto& th : threads) th.join();
    _exit(0);  // no destructors: the store is never closed
  }
  close(fds[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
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
