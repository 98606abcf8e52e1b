// What only the PostgreSQL stores promise (the shared behaviour is in the typed suites of
// job_store_test.cpp, session_store_test.cpp and cell_store_test.cpp): several processes on one
// database (modelled by several stores on one schema), LISTEN/NOTIFY wake-ups, versioned
// migrations, and store errors as Status (a lost server is kUnavailable, so HTTP answers 503).
// Skipped, saying why, without JP_TEST_POSTGRES_URL.
#include "service/store/postgres_job_store.h"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "service/store/postgres_cell_store.h"
#include "service/store/postgres_db.h"
#include "service/store/postgres_session_store.h"
#include "service/worker/worker_pool.h"
#include "store_test_util.h"

namespace jp::service {
namespace {

using testing_util::MakeNewJob;
using testing_util::ScratchSchema;

constexpr std::int64_t kT0 = 1'700'000'000'000;

class PostgresStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string why = testing_util::PostgresSkipReason(); !why.empty()) GTEST_SKIP() << why;
  }
  std::unique_ptr<PostgresJobStore> OpenJobs() {
    auto store = PostgresJobStore::Open(schema_.url());
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    return store.ok() ? std::move(store).value() : nullptr;
  }
  ScratchSchema schema_;
};

TEST_F(PostgresStoreTest, TwoReplicasClaimEveryJobExactlyOnce) {
  constexpr int kJobs = 200, kThreadsPerReplica = 3;
  auto a = OpenJobs();
  auto b = OpenJobs();
  ASSERT_TRUE(a && b);
  std::set<std::string> created;
  for (int i = 0; i < kJobs; ++i) {
    JobStore& via = i % 2 ? *a : *b;
    auto r = via.Create(MakeNewJob(kT0 + i % 5), 0);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    created.insert(r->job.id);
  }
  std::mutex mu;
  std::vector<std::string> claimed;
  std::vector<std::thread> threads;
  for (int t = 0; t < 2 * kThreadsPerReplica; ++t) {
    JobStore& via = t % 2 ? *a : *b;
    threads.emplace_back([&, t] {
      for (;;) {
        auto r = via.ClaimNext("w" + std::to_string(t), 10'000, kT0);
        ASSERT_TRUE(r.ok()) << r.status().ToString();
        if (!r->has_value()) return;
        std::lock_guard<std::mutex> lock(mu);
        claimed.push_back((*r)->id);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(claimed.size(), static_cast<std::size_t>(kJobs)) << "no job claimed twice";
  EXPECT_EQ(std::set<std::string>(claimed.begin(), claimed.end()), created) << "none missed";
  EXPECT_EQ(a->Counts()->running, kJobs);
}

TEST_F(PostgresStoreTest, TheSameIdempotencyKeyOnTwoReplicasMakesOneJob) {
  auto a = OpenJobs();
  auto b = OpenJobs();
  ASSERT_TRUE(a && b);
  std::vector<std::string> ids(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      auto r = (t % 2 ? *a : *b).Create(MakeNewJob(kT0, "{\"o\":1}", "same-key"), 0);
      ASSERT_TRUE(r.ok()) << r.status().ToString();
      ids[t] = r->job.id;
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 1u);
  EXPECT_EQ(a->Counts()->queued, 1);
}

TEST_F(PostgresStoreTest, AJobQueuedOnOneReplicaWakesTheOther) {
  auto idle = OpenJobs();
  auto busy = OpenJobs();
  ASSERT_TRUE(idle && busy);
  std::mutex mu;
  std::condition_variable woken;
  int calls = 0;
  idle->SetQueuedHook([&] {
    std::lock_guard<std::mutex> lock(mu);
    ++calls;
    woken.notify_all();
  });
  auto wait_for_calls = [&](int n) {
    std::unique_lock<std::mutex> lock(mu);
    return woken.wait_for(lock, std::chrono::seconds(30), [&] { return calls >= n; });
  };
  ASSERT_TRUE(wait_for_calls(1)) << "the listener calls once when it starts listening";
  ASSERT_TRUE(busy->Create(MakeNewJob(kT0), 0).ok());
  EXPECT_TRUE(wait_for_calls(2)) << "no wake-up for a job queued by the other replica";

  auto claimed = busy->ClaimNext("w1", 10, kT0);
  ASSERT_TRUE(claimed.ok() && claimed->has_value());
  ASSERT_TRUE(busy->Requeue((*claimed)->id, "w1").ok());
  EXPECT_TRUE(wait_for_calls(3)) << "a requeued job wakes too";

  idle->SetQueuedHook({});  // returns once the listener has stopped (the test would hang)
}

TEST_F(PostgresStoreTest, AnIdleWorkerPoolClaimsAJobQueuedByAnotherReplicaAtOnce) {
  auto pool_store = OpenJobs();
  auto other = OpenJobs();
  ASSERT_TRUE(pool_store && other);
  WorkerPoolOptions options;
  options.workers = 1;
  options.poll_interval = std::chrono::hours(1);  // only a wake-up can get the job claimed
  options.runner = [](const std::string&, const RunOptions&, const ProgressFn&) {
    return Result<std::string>(std::string("{\"bins\":[]}"));
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  auto wait_done = [&](const std::string& id) {
    while (std::chrono::steady_clock::now() < deadline) {
      if (other->Get(id)->status == JobStatus::kSucceeded) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  };
  // A first job, there before the pool starts, is claimed by its first look; then the worker
  // finds the queue empty and waits (busy 0): from here on only a wake-up gets a job claimed.
  auto first = other->Create(MakeNewJob(kT0), 0);
  ASSERT_TRUE(first.ok());
  WorkerPool pool(*pool_store, options);
  pool.Start();
  ASSERT_TRUE(wait_done(first->job.id));
  while (pool.busy() != 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  auto second = other->Create(MakeNewJob(kT0 + 1), 0);
  ASSERT_TRUE(second.ok());
  EXPECT_TRUE(wait_done(second->job.id)) << "the pool was never woken for the second job";
  pool.Stop(std::chrono::milliseconds(0));
}

TEST_F(PostgresStoreTest, ALostServerIsUnavailableAndAReconnectHeals) {
  auto bad = PostgresJobStore::Open("postgresql://jampacker@/jampacker?host=/nonexistent-dir");
  EXPECT_EQ(bad.status().code(), StatusCode::kUnavailable) << bad.status().ToString();

  auto store = OpenJobs();
  ASSERT_TRUE(store);
  auto job = store->Create(MakeNewJob(kT0), 0);
  ASSERT_TRUE(job.ok());
  // The server drops every connection of this test (an administrator, a failover, a restart):
  // the pool's idle connections are dead, and the next call reconnects.
  ScratchSchema::Admin(
      "SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE application_name = '" +
      schema_.name() + "'");
  auto got = store->Get(job->job.id);
  if (!got.ok()) {
    EXPECT_EQ(got.status().code(), StatusCode::kUnavailable) << got.status().ToString();
    got = store->Get(job->job.id);
  }
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  EXPECT_EQ(got->id, job->job.id);
  auto claimed = store->ClaimNext("w1", 1000, kT0);
  ASSERT_TRUE(claimed.ok()) << claimed.status().ToString();
  EXPECT_TRUE(claimed->has_value());
}

TEST_F(PostgresStoreTest, MigrationsAreVersionedAndRunOnceForConcurrentStarts) {
  std::vector<std::thread> threads;
  std::vector<Status> opened(4, Status::Ok());
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      auto jobs = PostgresJobStore::Open(schema_.url());
      auto sessions = PostgresSessionStore::Open(schema_.url());
      auto cells = PostgresCellStore::Open(schema_.url());
      opened[t] = !jobs.ok() ? jobs.status() : !sessions.ok() ? sessions.status() : cells.status();
    });
  }
  for (auto& th : threads) th.join();
  for (const Status& s : opened) EXPECT_TRUE(s.ok()) << s.ToString();

  auto conn = PgConnection::Open(schema_.url());
  ASSERT_TRUE(conn.ok());
  auto versions = (*conn)->Query("SELECT component, version FROM schema_versions ORDER BY 1");
  ASSERT_TRUE(versions.ok()) << versions.status().ToString();
  ASSERT_EQ(versions->size(), 4);
  EXPECT_EQ(versions->Text(0, 0), "callbacks");
  EXPECT_EQ(versions->Int(0, 1), kPostgresCallbackSchemaVersion);
  EXPECT_EQ(versions->Text(1, 0), "cells");
  EXPECT_EQ(versions->Text(2, 0), "jobs");
  EXPECT_EQ(versions->Int(2, 1), kPostgresJobSchemaVersion);
  EXPECT_EQ(versions->Text(3, 0), "sessions");

  // Data survives reopening; a database from a newer build is refused, not rewritten.
  std::string id;
  {
    auto store = OpenJobs();
    ASSERT_TRUE(store);
    id = store->Create(MakeNewJob(kT0), 0)->job.id;
  }
  auto reopened = OpenJobs();
  ASSERT_TRUE(reopened);
  EXPECT_TRUE(reopened->Get(id).ok());
  ASSERT_TRUE(
      (*conn)->Exec("UPDATE schema_versions SET version = 99 WHERE component = 'jobs'").ok());
  EXPECT_EQ(PostgresJobStore::Open(schema_.url()).status().code(), StatusCode::kFailedPrecondition);
}

TEST_F(PostgresStoreTest, TwoReplicasClaimEveryDueCallbackExactlyOnce) {
  constexpr int kJobs = 100, kThreadsPerReplica = 3;
  auto a = OpenJobs();
  auto b = OpenJobs();
  ASSERT_TRUE(a && b);
  std::set<std::string> finished;
  for (int i = 0; i < kJobs; ++i) {
    NewJob job = MakeNewJob(kT0);
    job.callback_url = "https://wms.example.com/done";
    auto r = (i % 2 ? *a : *b).Create(job, 0);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_TRUE(a->RequestCancel(r->job.id, kT0 + i % 7).ok());  // finished: due
    finished.insert(r->job.id);
  }
  std::mutex mu;
  std::vector<std::string> claimed;
  std::vector<std::thread> threads;
  for (int t = 0; t < 2 * kThreadsPerReplica; ++t) {
    JobStore& via = t % 2 ? *a : *b;
    threads.emplace_back([&, t] {
      for (;;) {
        auto r = via.ClaimCallback("d" + std::to_string(t), 60'000, kT0 + 10);
        ASSERT_TRUE(r.ok()) << r.status().ToString();
        if (!r->has_value()) return;
        std::lock_guard<std::mutex> lock(mu);
        claimed.push_back((*r)->job_id);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(claimed.size(), static_cast<std::size_t>(kJobs)) << "no delivery claimed twice";
  EXPECT_EQ(std::set<std::string>(claimed.begin(), claimed.end()), finished) << "none missed";
}

TEST_F(PostgresStoreTest, PendingCallbacksSurviveReopening) {
  std::string id;
  {
    auto store = OpenJobs();
    ASSERT_TRUE(store);
    NewJob job = MakeNewJob(kT0);
    job.callback_url = "http://wms.example.com/done";
    id = store->Create(job, 0)->job.id;
    ASSERT_TRUE(store->RequestCancel(id, kT0 + 1).ok());
    ASSERT_TRUE(store->ClaimCallback("d1", 100, kT0 + 2)->has_value());
    ASSERT_TRUE(store->RecordCallbackAttempt(id, "d1", "{}", kT0 + 50, kT0 + 3).ok());
  }
  auto store = OpenJobs();
  ASSERT_TRUE(store);
  EXPECT_FALSE(store->ClaimCallback("d2", 100, kT0 + 49)->has_value());
  auto resumed = store->ClaimCallback("d2", 100, kT0 + 50);
  ASSERT_TRUE(resumed.ok() && resumed->has_value()) << resumed.status().ToString();
  EXPECT_EQ((*resumed)->job_id, id);
  EXPECT_EQ((*resumed)->url, "http://wms.example.com/done");
  EXPECT_EQ((*resumed)->attempts, 1);
  EXPECT_EQ((*resumed)->finished_at_ms, kT0 + 1);
}

TEST(PostgresDbTest, TextArraysQuoteEveryElement) {
  EXPECT_EQ(PgTextArray({}), "{}");
  EXPECT_EQ(PgTextArray({"a", "b c", "q\"uote", "back\\slash", "", "NULL", "{x,y}"}),
            "{\"a\",\"b c\",\"q\\\"uote\",\"back\\\\slash\",\"\",\"NULL\",\"{x,y}\"}");
}

TEST_F(PostgresStoreTest, EventBatchesKeepTheirBytes) {
  auto store = OpenJobs();
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->Create(MakeNewJob(kT0), 0).ok());
  auto job = store->ClaimNext("w1", 1000, kT0);
  ASSERT_TRUE(job.ok() && job->has_value());
  const std::vector<JobStore::NewEvent> batch = {
      {"a", R"({"s":"quote \" and back\\slash"})"}, {"b", "NULL"}, {"c", R"({"u":"é,{}"})"}};
  auto last = store->AppendEvents((*job)->id, "w1", batch, kT0);
  ASSERT_TRUE(last.ok()) << last.status().ToString();
  auto events = store->ReadEvents((*job)->id, 2, 10);
  ASSERT_TRUE(events.ok());
  ASSERT_EQ(events->size(), 3u);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    EXPECT_EQ((*events)[i].type, batch[i].type);
    EXPECT_EQ((*events)[i].payload, batch[i].payload);
  }
  // PostgreSQL text holds no NUL byte: refused, never stored truncated.
  const std::string with_nul("{\"a\":1}\0x", 9);
  EXPECT_EQ(store->AppendEvent((*job)->id, "w1", "d", with_nul, kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(store->Get((*job)->id)->event_seq, *last);
}

}  // namespace
}  // namespace jp::service
