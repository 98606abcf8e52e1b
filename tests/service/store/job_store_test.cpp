// One suite, run against every JobStore implementation (memory, SQLite, PostgreSQL when
// JP_TEST_POSTGRES_URL names a test database): they must behave identically. Covers
// job_store.cpp (the validating front) and memory_job_store.cpp; the SQLite-only promises are in
// sqlite_job_store_test.cpp, the PostgreSQL-only ones in postgres_job_store_test.cpp.
#include <algorithm>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "service/store/job_id.h"
#include "service/store/memory_job_store.h"
#include "service/store/page_token.h"
#include "service/store/postgres_job_store.h"
#include "service/store/sqlite_job_store.h"
#include "store_test_util.h"

namespace jp::service {
namespace {

using testing_util::MakeNewJob;
using testing_util::ScratchDb;

constexpr std::int64_t kT0 = 1'700'000'000'000;

using MemoryFactory = testing_util::MemoryFactoryOf<JobStore, MemoryJobStore>;
using SqliteFactory = testing_util::SqliteFactoryOf<JobStore, SqliteJobStore>;
using PostgresFactory = testing_util::PostgresFactoryOf<JobStore, PostgresJobStore, MemoryJobStore>;

template <typename Factory>
class JobStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string why = testing_util::SkipReason<Factory>(); !why.empty()) GTEST_SKIP() << why;
    store_ = factory_.Make();
  }

  Job CreateJob(std::int64_t now = kT0, const std::string& key = "",
                const std::string& body = "{\"order_id\":\"PO-1\"}") {
    auto r = store_->Create(MakeNewJob(now, body, key), 0);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r->job;
  }
  Job ClaimOne(const std::string& worker = "w1", std::int64_t lease = 1000,
               std::int64_t now = kT0) {
    auto r = store_->ClaimNext(worker, lease, now);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_TRUE(r->has_value());
    return r->value_or(Job{});
  }
  Job GetJob(const std::string& id) {
    auto r = store_->Get(id);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() ? *r : Job{};
  }

  Factory factory_;
  std::unique_ptr<JobStore> store_;
};

using Stores = ::testing::Types<MemoryFactory, SqliteFactory, PostgresFactory>;
using testing_util::StoreNames;
TYPED_TEST_SUITE(JobStoreTest, Stores, StoreNames);

TYPED_TEST(JobStoreTest, CreateThenGetReturnsTheQueuedJob) {
  auto r = this->store_->Create(MakeNewJob(kT0, "{\"a\":1}", "key-1"), 0);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->created);
  const Job& j = r->job;
  EXPECT_EQ(j.id.size(), 33u);
  EXPECT_EQ(j.id[0], 'j');
  EXPECT_EQ(j.status, JobStatus::kQueued);
  EXPECT_EQ(j.order_json, "{\"a\":1}");
  EXPECT_EQ(j.idempotency_key, "key-1");
  EXPECT_EQ(j.total, 12);
  EXPECT_EQ(j.created_at_ms, kT0);
  EXPECT_EQ(j.attempts, 0);
  EXPECT_EQ(j.version, 1);

  Job got = this->GetJob(j.id);
  EXPECT_EQ(got.id, j.id);
  EXPECT_EQ(got.order_json, j.order_json);
  EXPECT_EQ(got.body_sha256, j.body_sha256);
  EXPECT_EQ(got.version, 1);
  EXPECT_EQ(this->store_->Get("j000000000000000000000000").status().code(), StatusCode::kNotFound);
}

TYPED_TEST(JobStoreTest, SameKeySameBodyReturnsTheExistingJob) {
  Job first = this->CreateJob(kT0, "k");
  auto again = this->store_->Create(MakeNewJob(kT0 + 5, "{\"order_id\":\"PO-1\"}", "k"), 0);
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->created);
  EXPECT_EQ(again->job.id, first.id);
  EXPECT_EQ(again->job.created_at_ms, kT0);
  EXPECT_EQ(this->store_->Counts()->queued, 1);
}

TYPED_TEST(JobStoreTest, SameKeyOtherBodyIsAlreadyExists) {
  this->CreateJob(kT0, "k");
  auto other = this->store_->Create(MakeNewJob(kT0, "{\"order_id\":\"PO-2\"}", "k"), 0);
  EXPECT_EQ(other.status().code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(this->store_->Counts()->queued, 1);
}

TYPED_TEST(JobStoreTest, JobsWithoutKeyAreNeverDeduplicated) {
  Job a = this->CreateJob();
  Job b = this->CreateJob();
  EXPECT_NE(a.id, b.id);
  EXPECT_EQ(this->store_->Counts()->queued, 2);
}

TYPED_TEST(JobStoreTest, QueueLimitIsResourceExhaustedButReplaysStillWork) {
  ASSERT_TRUE(this->store_->Create(MakeNewJob(kT0, "{}", "a"), 2).ok());
  ASSERT_TRUE(this->store_->Create(MakeNewJob(kT0), 2).ok());
  auto full = this->store_->Create(MakeNewJob(kT0), 2);
  EXPECT_EQ(full.status().code(), StatusCode::kResourceExhausted);
  auto replay = this->store_->Create(MakeNewJob(kT0, "{}", "a"), 2);
  ASSERT_TRUE(replay.ok());
  EXPECT_FALSE(replay->created);
  EXPECT_TRUE(this->store_->Create(MakeNewJob(kT0), 0).ok()) << "0 means no limit";
  this->ClaimOne();  // running jobs do not count against the queue
  this->ClaimOne();
  EXPECT_TRUE(this->store_->Create(MakeNewJob(kT0), 2).ok());
}

TYPED_TEST(JobStoreTest, ListIsNewestFirstAndPagesWithoutGapsOrRepeats) {
  std::vector<std::string> ids;  // created oldest first; equal times keep insertion order
  for (std::int64_t t : {10, 20, 20, 20, 30, 40, 40}) ids.push_back(this->CreateJob(kT0 + t).id);
  std::vector<std::string> expected(ids.rbegin(), ids.rend());

  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    auto page = this->store_->List(std::nullopt, 3, token);
    ASSERT_TRUE(page.ok()) << page.status().ToString();
    EXPECT_LE(page->jobs.size(), 3u);
    for (const Job& j : page->jobs) seen.push_back(j.id);
    token = page->next_page_token;
    ++pages;
  } while (!token.empty() && pages < 10);
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(pages, 3);

  auto exact = this->store_->List(std::nullopt, 7, "");
  ASSERT_TRUE(exact.ok());
  EXPECT_EQ(exact->jobs.size(), 7u);
  EXPECT_TRUE(exact->next_page_token.empty()) << "no token when nothing follows";
}

TYPED_TEST(JobStoreTest, ListFiltersByStatus) {
  Job a = this->CreateJob(kT0 + 1);
  Job b = this->CreateJob(kT0 + 2);
  Job c = this->CreateJob(kT0 + 3);
  EXPECT_EQ(this->ClaimOne().id, a.id);
  ASSERT_TRUE(this->store_->RequestCancel(c.id, kT0).ok());

  auto queued = this->store_->List(JobStatus::kQueued, 10, "");
  ASSERT_TRUE(queued.ok());
  ASSERT_EQ(queued->jobs.size(), 1u);
  EXPECT_EQ(queued->jobs[0].id, b.id);
  auto running = this->store_->List(JobStatus::kRunning, 10, "");
  ASSERT_EQ(running->jobs.size(), 1u);
  EXPECT_EQ(running->jobs[0].id, a.id);
  auto canceled = this->store_->List(JobStatus::kCanceled, 10, "");
  ASSERT_EQ(canceled->jobs.size(), 1u);
  EXPECT_EQ(canceled->jobs[0].id, c.id);
  EXPECT_TRUE(this->store_->List(JobStatus::kSucceeded, 10, "")->jobs.empty());

  for (int i = 0; i < 4; ++i) this->CreateJob(kT0 + 10 + i);
  auto first = this->store_->List(JobStatus::kQueued, 2, "");
  ASSERT_FALSE(first->next_page_token.empty());
  auto rest = this->store_->List(JobStatus::kQueued, 10, first->next_page_token);
  ASSERT_TRUE(rest.ok());
  EXPECT_EQ(rest->jobs.size(), 3u);
  for (const Job& j : rest->jobs) EXPECT_EQ(j.status, JobStatus::kQueued);
  EXPECT_EQ(rest->jobs.back().id, b.id);
}

// Tenants: each job keeps its creator's key id; a listing for one owner pages through exactly
// that owner's jobs (keyset-exact, whatever the others interleave), in every status filter.
TYPED_TEST(JobStoreTest, JobsKeepTheirOwnerAndListFiltersByOwnerAcrossPages) {
  std::vector<std::string> mine;
  for (int i = 0; i < 7; ++i) {
    NewJob job = MakeNewJob(kT0 + i / 2);  // equal times too: the tie-breaker must hold per owner
    job.owner = i % 3 == 0 ? "kother" : "kmine";
    auto r = this->store_->Create(job, 0);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_EQ(r->job.owner, job.owner);
    EXPECT_EQ(this->GetJob(r->job.id).owner, job.owner);
    if (job.owner == "kmine") mine.push_back(r->job.id);
  }
  this->CreateJob(kT0 + 9);  // owner "": keys off
  std::vector<std::string> seen;
  std::string token;
  for (int pages = 0; pages < 10; ++pages) {
    auto page = this->store_->List(std::nullopt, 2, token, std::string("kmine"));
    ASSERT_TRUE(page.ok()) << page.status().ToString();
    for (const Job& j : page->jobs) {
      EXPECT_EQ(j.owner, "kmine");
      seen.push_back(j.id);
    }
    token = page->next_page_token;
    if (token.empty()) break;
  }
  EXPECT_EQ(seen, std::vector<std::string>(mine.rbegin(), mine.rend()));
  EXPECT_EQ(this->store_->List(std::nullopt, 100, "")->jobs.size(), 8u) << "nullopt: everyone's";
  EXPECT_EQ(this->store_->List(std::nullopt, 100, "", std::string(""))->jobs.size(), 1u);
  EXPECT_TRUE(this->store_->List(std::nullopt, 10, "", std::string("knobody"))->jobs.empty());

  Job running = this->ClaimOne();
  auto queued_mine = this->store_->List(JobStatus::kQueued, 100, "", std::string("kmine"));
  ASSERT_TRUE(queued_mine.ok());
  for (const Job& j : queued_mine->jobs) {
    EXPECT_EQ(j.owner, "kmine");
    EXPECT_NE(j.id, running.id);
  }
  EXPECT_EQ(queued_mine->jobs.size(), mine.size() - (running.owner == "kmine" ? 1 : 0));
}

TYPED_TEST(JobStoreTest, OwnerOfReadsTheOwnerAndKnowsNoUnknownJob) {
  NewJob job = MakeNewJob(kT0);
  job.owner = "k1";
  Job made = this->store_->Create(job, 0)->job;
  EXPECT_EQ(*this->store_->OwnerOf(made.id), "k1");
  EXPECT_EQ(*this->store_->OwnerOf(this->CreateJob().id), "");
  EXPECT_EQ(this->store_->OwnerOf("jnope").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->OwnerOf("").status().code(), StatusCode::kNotFound);
}

// One tenant's Idempotency-Key never finds (or, through a 422, reveals) another tenant's job.
TYPED_TEST(JobStoreTest, IdempotencyKeysAreScopedPerOwner) {
  NewJob a = MakeNewJob(kT0, "{\"order_id\":\"A\"}", "same-key");
  a.owner = "ka";
  NewJob b = MakeNewJob(kT0, "{\"order_id\":\"B\"}", "same-key");
  b.owner = "kb";
  auto made_a = this->store_->Create(a, 0);
  auto made_b = this->store_->Create(b, 0);
  ASSERT_TRUE(made_a.ok() && made_b.ok());
  EXPECT_TRUE(made_b->created) << "another owner's key is another key";
  EXPECT_NE(made_a->job.id, made_b->job.id);
  auto replay_a = this->store_->Create(a, 0);
  ASSERT_TRUE(replay_a.ok());
  EXPECT_FALSE(replay_a->created);
  EXPECT_EQ(replay_a->job.id, made_a->job.id);
  NewJob a_other_body = b;
  a_other_body.owner = "ka";
  EXPECT_EQ(this->store_->Create(a_other_body, 0).status().code(), StatusCode::kAlreadyExists);

  // Deleting a finished job frees its key for that owner only.
  auto claimed = this->store_->ClaimNext("w1", 1000, kT0);
  ASSERT_TRUE(claimed.ok() && claimed->has_value());
  ASSERT_TRUE(
      this->store_->Finish((*claimed)->id, "w1", JobStatus::kFailed, "", "x", kT0 + 1).ok());
  ASSERT_TRUE(this->store_->Delete((*claimed)->id).ok());
  const NewJob& freed = (*claimed)->owner == "ka" ? a : b;
  const NewJob& kept = (*claimed)->owner == "ka" ? b : a;
  EXPECT_TRUE(this->store_->Create(freed, 0)->created);
  EXPECT_FALSE(this->store_->Create(kept, 0)->created);
}

TYPED_TEST(JobStoreTest, MalformedPageTokensAndLimitsAreInvalidArgument) {
  this->CreateJob();
  const std::string good = EncodePageToken({kT0, 5});
  ASSERT_EQ(good.size(), 32u);
  EXPECT_TRUE(this->store_->List(std::nullopt, 5, good).ok());
  std::string upper = good;
  std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
  std::string sign = good;
  sign[0] = '8';
  std::string bad_char = good;
  bad_char[20] = 'g';
  for (const std::string& token : {std::string("abc"), good + "0", good.substr(1), upper, sign,
                                   bad_char, std::string(32, ' '), std::string("null")}) {
    EXPECT_EQ(this->store_->List(std::nullopt, 5, token).status().code(),
              StatusCode::kInvalidArgument)
        << token;
  }
  EXPECT_EQ(this->store_->List(std::nullopt, 0, "").status().code(), StatusCode::kInvalidArgument);
}

TYPED_TEST(JobStoreTest, ClaimTakesTheOldestQueuedJobAndLeasesIt) {
  Job later = this->CreateJob(kT0 + 50);
  Job first = this->CreateJob(kT0 + 10);
  Job second = this->CreateJob(kT0 + 10);  // same time: insertion order decides

  auto c1 = this->store_->ClaimNext("w1", 1000, kT0 + 100);
  ASSERT_TRUE(c1.ok() && c1->has_value());
  const Job& j = **c1;
  EXPECT_EQ(j.id, first.id);
  EXPECT_EQ(j.status, JobStatus::kRunning);
  EXPECT_EQ(j.lease_owner, "w1");
  EXPECT_EQ(j.lease_expires_ms, kT0 + 1100);
  EXPECT_EQ(j.started_at_ms, kT0 + 100);
  EXPECT_EQ(j.attempts, 1);
  EXPECT_EQ(j.version, 2);
  EXPECT_EQ(this->GetJob(first.id).status, JobStatus::kRunning);

  EXPECT_EQ(this->ClaimOne("w2").id, second.id);
  EXPECT_EQ(this->ClaimOne("w3").id, later.id);
  auto none = this->store_->ClaimNext("w4", 1000, kT0);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
}

TYPED_TEST(JobStoreTest, ConcurrentClaimsTakeEachJobExactlyOnce) {
  constexpr int kJobs = 120, kThreads = 6;
  std::set<std::string> created;
  for (int i = 0; i < kJobs; ++i) created.insert(this->CreateJob(kT0 + i % 7).id);
  std::mutex mu;
  std::vector<std::string> claimed;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (;;) {
        auto r = this->store_->ClaimNext("w" + std::to_string(t), 1000, kT0);
        ASSERT_TRUE(r.ok()) << r.status().ToString();
        if (!r->has_value()) return;
        std::lock_guard<std::mutex> lock(mu);
        claimed.push_back((*r)->id);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(claimed.size(), static_cast<std::size_t>(kJobs));
  EXPECT_EQ(std::set<std::string>(claimed.begin(), claimed.end()), created);
  EXPECT_EQ(this->store_->Counts()->running, kJobs);
}

TYPED_TEST(JobStoreTest, HeartbeatRecordsProgressRenewsLeaseAndCarriesCancel) {
  Job job = this->CreateJob();
  Job claimed = this->ClaimOne("w1", 1000, kT0);
  auto hb = this->store_->Heartbeat(job.id, "w1", 5, 12, 1000, kT0 + 500);
  ASSERT_TRUE(hb.ok()) << hb.status().ToString();
  EXPECT_EQ(hb->placed, 5);
  EXPECT_EQ(hb->lease_expires_ms, kT0 + 1500);
  EXPECT_FALSE(hb->cancel_requested);
  EXPECT_EQ(hb->version, claimed.version + 1);
  // Only the lease changes: nothing visible, so no new version.
  auto same = this->store_->Heartbeat(job.id, "w1", 5, 12, 1000, kT0 + 600);
  EXPECT_EQ(same->version, hb->version);
  EXPECT_EQ(same->lease_expires_ms, kT0 + 1600);

  EXPECT_EQ(this->store_->Heartbeat(job.id, "w2", 6, 12, 1000, kT0).status().code(),
            StatusCode::kFailedPrecondition);
  EXPECT_EQ(this->store_->Heartbeat("jnope", "w1", 6, 12, 1000, kT0).status().code(),
            StatusCode::kNotFound);

  ASSERT_TRUE(this->store_->RequestCancel(job.id, kT0).ok());
  auto after = this->store_->Heartbeat(job.id, "w1", 7, 12, 1000, kT0 + 700);
  ASSERT_TRUE(after.ok());
  EXPECT_TRUE(after->cancel_requested);
  EXPECT_EQ(this->GetJob(job.id).placed, 7);
}

TYPED_TEST(JobStoreTest, FinishEndsARunningJobHeldByTheWorker) {
  Job a = this->CreateJob(kT0 + 1);
  Job b = this->CreateJob(kT0 + 2);
  this->ClaimOne("w1");
  this->ClaimOne("w2");
  EXPECT_EQ(this->store_->Finish(a.id, "w1", JobStatus::kRunning, "", "", kT0).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->Finish(a.id, "w2", JobStatus::kSucceeded, "{}", "", kT0).code(),
            StatusCode::kFailedPrecondition);
  ASSERT_TRUE(
      this->store_->Finish(a.id, "w1", JobStatus::kSucceeded, "{\"bins\":[]}", "", kT0 + 9).ok());
  ASSERT_TRUE(this->store_->Finish(b.id, "w2", JobStatus::kFailed, "", "it broke", kT0 + 9).ok());

  Job done = this->GetJob(a.id);
  EXPECT_EQ(done.status, JobStatus::kSucceeded);
  EXPECT_EQ(done.result_json, "{\"bins\":[]}");
  EXPECT_EQ(done.finished_at_ms, kT0 + 9);
  EXPECT_TRUE(done.lease_owner.empty());
  Job failed = this->GetJob(b.id);
  EXPECT_EQ(failed.status, JobStatus::kFailed);
  EXPECT_EQ(failed.error, "it broke");
  EXPECT_TRUE(failed.result_json.empty());

  EXPECT_EQ(this->store_->Finish(a.id, "w1", JobStatus::kFailed, "", "again", kT0).code(),
            StatusCode::kFailedPrecondition);
  EXPECT_EQ(this->store_->Finish("jnope", "w1", JobStatus::kFailed, "", "", kT0).code(),
            StatusCode::kNotFound);
}

TYPED_TEST(JobStoreTest, RequeueReturnsTheJobWithoutCountingTheAttempt) {
  Job job = this->CreateJob();
  this->ClaimOne("w1");
  ASSERT_TRUE(this->store_->Heartbeat(job.id, "w1", 4, 12, 1000, kT0).ok());
  EXPECT_EQ(this->store_->Requeue(job.id, "w2").code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(this->store_->Requeue(job.id, "w1").ok());
  Job back = this->GetJob(job.id);
  EXPECT_EQ(back.status, JobStatus::kQueued);
  EXPECT_EQ(back.attempts, 0);
  EXPECT_EQ(back.placed, 0);
  EXPECT_TRUE(back.lease_owner.empty());
  EXPECT_EQ(back.started_at_ms, 0);
  EXPECT_EQ(this->store_->Requeue(job.id, "w1").code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(this->ClaimOne("w3").attempts, 1);
}

TYPED_TEST(JobStoreTest, CancelQueuedAtOnceRunningByFlagFinishedRefused) {
  Job queued = this->CreateJob(kT0 + 2);
  Job running = this->CreateJob(kT0 + 1);
  this->ClaimOne("w1");

  auto c1 = this->store_->RequestCancel(queued.id, kT0 + 50);
  ASSERT_TRUE(c1.ok());
  EXPECT_EQ(c1->status, JobStatus::kCanceled);
  EXPECT_EQ(c1->finished_at_ms, kT0 + 50);
  EXPECT_FALSE(c1->error.empty());

  auto c2 = this->store_->RequestCancel(running.id, kT0 + 50);
  ASSERT_TRUE(c2.ok());
  EXPECT_EQ(c2->status, JobStatus::kRunning);
  EXPECT_TRUE(c2->cancel_requested);
  auto c3 = this->store_->RequestCancel(running.id, kT0 + 60);  // asking twice changes nothing
  ASSERT_TRUE(c3.ok());
  EXPECT_EQ(c3->version, c2->version);

  EXPECT_EQ(this->store_->RequestCancel(queued.id, kT0).status().code(),
            StatusCode::kFailedPrecondition);
  EXPECT_EQ(this->store_->RequestCancel("jnope", kT0).status().code(), StatusCode::kNotFound);
}

TYPED_TEST(JobStoreTest, OnlyFinishedJobsCanBeDeleted) {
  Job running = this->CreateJob(kT0 + 1, "rk");
  Job queued = this->CreateJob(kT0 + 2);
  this->ClaimOne("w1");
  EXPECT_EQ(this->store_->Delete(queued.id).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(this->store_->Delete(running.id).code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(this->store_->Finish(running.id, "w1", JobStatus::kSucceeded, "{}", "", kT0).ok());
  EXPECT_TRUE(this->store_->Delete(running.id).ok());
  EXPECT_EQ(this->store_->Get(running.id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Delete(running.id).code(), StatusCode::kNotFound);
  // A deleted job frees its idempotency key.
  auto reused = this->store_->Create(MakeNewJob(kT0, "{\"other\":1}", "rk"), 0);
  ASSERT_TRUE(reused.ok());
  EXPECT_TRUE(reused->created);
}

TYPED_TEST(JobStoreTest, RecoverExpiredRequeuesJobsWhoseLeaseRanOut) {
  Job a = this->CreateJob(kT0 + 1);
  Job b = this->CreateJob(kT0 + 2);
  this->ClaimOne("w1", 100, kT0);  // lease until kT0+100
  this->ClaimOne("w2", 500, kT0);  // lease until kT0+500
  ASSERT_TRUE(this->store_->Heartbeat(a.id, "w1", 3, 12, 100, kT0).ok());

  EXPECT_EQ(*this->store_->RecoverExpired(kT0 + 50, 3), 0);
  EXPECT_EQ(*this->store_->RecoverExpired(kT0 + 101, 3), 1);
  Job back = this->GetJob(a.id);
  EXPECT_EQ(back.status, JobStatus::kQueued);
  EXPECT_TRUE(back.lease_owner.empty());
  EXPECT_EQ(back.placed, 0);
  EXPECT_EQ(back.attempts, 1) << "a crashed attempt still counts";
  EXPECT_EQ(this->GetJob(b.id).status, JobStatus::kRunning);
  EXPECT_EQ(this->store_->Heartbeat(a.id, "w1", 4, 12, 100, kT0).status().code(),
            StatusCode::kFailedPrecondition)
      << "the old worker lost the job";
  EXPECT_EQ(this->ClaimOne("w3", 100, kT0 + 200).attempts, 2);

  // Recovery is by lease only: a restart never touches a job whose lease is live, whoever
  // (another replica) holds it.
  EXPECT_EQ(*this->store_->RecoverExpired(kT0 + 300, 3), 0);
  EXPECT_EQ(this->GetJob(b.id).status, JobStatus::kRunning);
  EXPECT_EQ(this->GetJob(b.id).lease_owner, "w2");
  ASSERT_TRUE(this->store_->Heartbeat(a.id, "w3", 1, 12, 1000, kT0 + 300).ok());  // renewed
  EXPECT_EQ(*this->store_->RecoverExpired(kT0 + 501, 3), 1);  // b's lease ran out, a's did not
  EXPECT_EQ(this->GetJob(a.id).lease_owner, "w3");
  EXPECT_EQ(this->store_->Counts()->queued, 1);
  EXPECT_EQ(this->store_->Counts()->running, 1);
}

TYPED_TEST(JobStoreTest, RecoverExpiredFailsJobsOutOfAttemptsAndCancelsRequestedOnes) {
  Job job = this->CreateJob(kT0 + 1);
  Job flagged = this->CreateJob(kT0 + 2);
  for (int attempt = 1; attempt <= 2; ++attempt) {
    EXPECT_EQ(this->ClaimOne("w", 10, kT0).id, job.id);
    ASSERT_TRUE(this->store_->RecoverExpired(kT0 + 100, 2).ok());
  }
  Job failed = this->GetJob(job.id);
  EXPECT_EQ(failed.status, JobStatus::kFailed);
  EXPECT_EQ(failed.error,
            "abandoned after 2 attempts: the worker stopped (crash or shutdown) while running it");
  EXPECT_EQ(failed.finished_at_ms, kT0 + 100);

  EXPECT_EQ(this->ClaimOne("w", 10, kT0).id, flagged.id);
  ASSERT_TRUE(this->store_->RequestCancel(flagged.id, kT0).ok());
  EXPECT_EQ(*this->store_->RecoverExpired(kT0 + 100, 2), 1);
  EXPECT_EQ(this->GetJob(flagged.id).status, JobStatus::kCanceled);
  EXPECT_EQ(this->store_->RecoverExpired(kT0, 0).status().code(), StatusCode::kInvalidArgument);
}

TYPED_TEST(JobStoreTest, CountsTallyEveryStatus) {
  for (int i = 0; i < 6; ++i) this->CreateJob(kT0 + i);
  Job r1 = this->ClaimOne("w1");
  Job r2 = this->ClaimOne("w2");
  Job r3 = this->ClaimOne("w3");
  this->ClaimOne("w4");
  ASSERT_TRUE(this->store_->Finish(r1.id, "w1", JobStatus::kSucceeded, "{}", "", kT0).ok());
  ASSERT_TRUE(this->store_->Finish(r2.id, "w2", JobStatus::kFailed, "", "x", kT0).ok());
  ASSERT_TRUE(this->store_->Finish(r3.id, "w3", JobStatus::kCanceled, "", "canceled", kT0).ok());
  auto c = this->store_->Counts();
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->queued, 2);
  EXPECT_EQ(c->running, 1);
  EXPECT_EQ(c->succeeded, 1);
  EXPECT_EQ(c->failed, 1);
  EXPECT_EQ(c->canceled, 1);
}

TYPED_TEST(JobStoreTest, VersionBumpsOnEveryVisibleChange) {
  Job job = this->CreateJob();
  std::int64_t v = job.version;
  auto expect_bump = [&](const char* step) {
    std::int64_t now = this->GetJob(job.id).version;
    EXPECT_EQ(now, v + 1) << step;
    v = now;
  };
  this->ClaimOne("w1");
  expect_bump("claim");
  ASSERT_TRUE(this->store_->Heartbeat(job.id, "w1", 1, 12, 1000, kT0).ok());
  expect_bump("progress");
  ASSERT_TRUE(this->store_->Requeue(job.id, "w1").ok());
  expect_bump("requeue");
  this->ClaimOne("w1");
  expect_bump("claim again");
  ASSERT_TRUE(this->store_->RequestCancel(job.id, kT0).ok());
  expect_bump("cancel requested");
  ASSERT_TRUE(this->store_->RecoverExpired(kT0 + 1001, 5).ok());  // the lease ran out
  expect_bump("recovered (canceled)");

  Job other = this->CreateJob(kT0 + 1);
  job = other;
  v = other.version;
  this->ClaimOne("w1");
  expect_bump("claim other");
  ASSERT_TRUE(this->store_->Finish(other.id, "w1", JobStatus::kSucceeded, "{}", "", kT0).ok());
  expect_bump("finish");
}

TYPED_TEST(JobStoreTest, KindAndTypedColumnsAreStored) {
  NewJob n = MakeNewJob(kT0, R"({"order_id":"PO-9","planner":"ep-ffd"})");
  n.order_id = "PO-9";
  n.planner = "ep-ffd";
  n.total = 42;
  auto created = this->store_->Create(n, 0);
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  EXPECT_EQ(created->job.kind, JobKind::kPack);
  n = MakeNewJob(kT0 + 1, "{\"trajectory\":[]}");
  n.kind = JobKind::kExecute;
  auto execute = this->store_->Create(n, 0);
  ASSERT_TRUE(execute.ok());
  EXPECT_EQ(this->GetJob(execute->job.id).kind, JobKind::kExecute);

  Job got = this->GetJob(created->job.id);
  EXPECT_EQ(got.kind, JobKind::kPack);
  EXPECT_EQ(got.order_id, "PO-9");
  EXPECT_EQ(got.planner, "ep-ffd");
  EXPECT_EQ(got.units, 42);
  auto page = this->store_->List(std::nullopt, 10, "");
  ASSERT_TRUE(page.ok());
  ASSERT_EQ(page->jobs.size(), 2u);
  EXPECT_EQ(page->jobs[1].order_id, "PO-9");  // listings carry the typed columns
  EXPECT_EQ(page->jobs[1].units, 42);
  EXPECT_EQ(page->jobs[1].order_json, "") << "and not the stored order";
  EXPECT_EQ(page->jobs[0].kind, JobKind::kExecute);
  EXPECT_EQ(JobKindName(JobKind::kExecute), std::string("execute"));
  EXPECT_EQ(ParseJobKind("pack"), JobKind::kPack);
  EXPECT_EQ(ParseJobKind("fly"), std::nullopt);
}

// The status of each "status" event of `id`, in order.
template <typename Store>
std::vector<std::string> StatusTrail(Store& store, const std::string& id) {
  std::vector<std::string> trail;
  auto events = store.ReadEvents(id, 0, kMaxEventPage);
  EXPECT_TRUE(events.ok()) << events.status().ToString();
  std::int64_t expect_seq = 1;
  for (const JobEvent& e : *events) {
    EXPECT_EQ(e.seq, expect_seq++) << "no gaps";
    if (e.type != "status") continue;
    auto at = e.payload.find("\"status\":\"");
    EXPECT_NE(at, std::string::npos) << e.payload;
    at += 10;
    trail.push_back(e.payload.substr(at, e.payload.find('"', at) - at));
  }
  return trail;
}

TYPED_TEST(JobStoreTest, EveryStateChangeAppendsAStatusEvent) {
  Job job = this->CreateJob();
  EXPECT_EQ(job.event_seq, 1);
  this->ClaimOne("w1", 1000, kT0 + 1);
  ASSERT_TRUE(this->store_->Heartbeat(job.id, "w1", 3, 12, 1000, kT0 + 2).ok());
  ASSERT_TRUE(this->store_->Heartbeat(job.id, "w1", 3, 12, 1000, kT0 + 3).ok());  // renewal only
  auto appended = this->store_->AppendEvent(job.id, "w1", "plan", R"({"bins":2})", kT0 + 4);
  ASSERT_TRUE(appended.ok()) << appended.status().ToString();
  EXPECT_EQ(*appended, 4);
  ASSERT_TRUE(this->store_->Finish(job.id, "w1", JobStatus::kSucceeded, "{}", "", kT0 + 5).ok());
  EXPECT_EQ(StatusTrail(*this->store_, job.id),
            (std::vector<std::string>{"queued", "running", "running", "succeeded"}));
  EXPECT_EQ(this->GetJob(job.id).event_seq, 5);

  auto events = this->store_->ReadEvents(job.id, 0, 100);
  ASSERT_TRUE(events.ok());
  ASSERT_EQ(events->size(), 5u);
  EXPECT_EQ((*events)[3].type, "plan");
  EXPECT_EQ((*events)[3].payload, R"({"bins":2})");
  EXPECT_EQ((*events)[3].at_ms, kT0 + 4);
  EXPECT_EQ((*events)[2].payload.find("\"placed\":3") != std::string::npos, true);
  // Read after a seq, with a limit.
  auto after = this->store_->ReadEvents(job.id, 2, 2);
  ASSERT_TRUE(after.ok());
  ASSERT_EQ(after->size(), 2u);
  EXPECT_EQ((*after)[0].seq, 3);
  EXPECT_EQ((*after)[1].seq, 4);
  EXPECT_TRUE(this->store_->ReadEvents(job.id, 5, 10)->empty());
  EXPECT_TRUE(this->store_->ReadEvents(job.id, 99, 10)->empty());
  EXPECT_EQ(this->store_->ReadEvents(job.id, -1, 10).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->ReadEvents(job.id, 0, 0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->ReadEvents(job.id, 0, kMaxEventPage + 1).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->ReadEvents("jnope", 0, 10).status().code(), StatusCode::kNotFound);

  // Only the holder of a running job appends; "status" is the store's own type.
  EXPECT_EQ(this->store_->AppendEvent(job.id, "w1", "plan", "{}", kT0).status().code(),
            StatusCode::kFailedPrecondition);
  Job other = this->CreateJob(kT0 + 10);
  this->ClaimOne("w2", 1000, kT0 + 10);
  EXPECT_EQ(this->store_->AppendEvent(other.id, "w1", "plan", "{}", kT0).status().code(),
            StatusCode::kFailedPrecondition);
  EXPECT_EQ(this->store_->AppendEvent(other.id, "w2", "status", "{}", kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->AppendEvent(other.id, "w2", "Bad Type", "{}", kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->AppendEvent(other.id, "w2", "plan", "{\n}", kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(
      this->store_
          ->AppendEvent(other.id, "w2", "plan", std::string(kMaxEventPayloadBytes + 1, 'x'), kT0)
          .status()
          .code(),
      StatusCode::kInvalidArgument);

  // Deleting a job deletes its log.
  ASSERT_TRUE(this->store_->Delete(job.id).ok());
  EXPECT_EQ(this->store_->ReadEvents(job.id, 0, 10).status().code(), StatusCode::kNotFound);
}

TYPED_TEST(JobStoreTest, CancelRequeueAndRecoveryAreLogged) {
  Job queued = this->CreateJob(kT0);
  ASSERT_TRUE(this->store_->RequestCancel(queued.id, kT0 + 1).ok());
  EXPECT_EQ(StatusTrail(*this->store_, queued.id),
            (std::vector<std::string>{"queued", "canceled"}));

  Job job = this->CreateJob(kT0 + 1);
  this->ClaimOne("w1", 100, kT0 + 2);
  ASSERT_TRUE(this->store_->Requeue(job.id, "w1").ok());
  this->ClaimOne("w2", 100, kT0 + 3);
  EXPECT_EQ(*this->store_->RecoverExpired(kT0 + 200, 3), 1);
  EXPECT_EQ(StatusTrail(*this->store_, job.id),
            (std::vector<std::string>{"queued", "running", "queued", "running", "queued"}));
}

TYPED_TEST(JobStoreTest, ProgressEventsAreBoundedStateChangesAreNot) {
  Job job = this->CreateJob();
  this->ClaimOne("w1", 1000, kT0);
  for (std::int64_t i = 1; i <= kMaxProgressEventSeq + 50; ++i) {
    ASSERT_TRUE(
        this->store_->Heartbeat(job.id, "w1", i, kMaxProgressEventSeq + 50, 1000, kT0).ok());
  }
  Job mid = this->GetJob(job.id);
  EXPECT_EQ(mid.event_seq, kMaxProgressEventSeq) << "progress stops being logged at the bound";
  EXPECT_EQ(mid.placed, kMaxProgressEventSeq + 50) << "while the row keeps the progress";
  ASSERT_TRUE(this->store_->Finish(job.id, "w1", JobStatus::kSucceeded, "{}", "", kT0).ok());
  auto last = this->store_->ReadEvents(job.id, kMaxProgressEventSeq, 10);
  ASSERT_TRUE(last.ok());
  ASSERT_EQ(last->size(), 1u);
  EXPECT_NE((*last)[0].payload.find("\"succeeded\""), std::string::npos);
}

TYPED_TEST(JobStoreTest, TheFrontValidatesForEveryStore) {
  EXPECT_EQ(this->store_->ClaimNext("", 100, kT0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->ClaimNext("w", 0, kT0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->Create(MakeNewJob(kT0, ""), 0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->Create(MakeNewJob(kT0), -1).status().code(),
            StatusCode::kInvalidArgument);
  Job job = this->CreateJob();
  this->ClaimOne("w1");
  EXPECT_EQ(this->store_->Heartbeat(job.id, "w1", -1, 12, 100, kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->Heartbeat(job.id, "w1", 1, 12, 0, kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->Finish(job.id, "w1", JobStatus::kRunning, "", "", kT0).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(this->store_->Get("").status().code(), StatusCode::kNotFound);
  // Local stores read without waiting; a network store does not.
  EXPECT_EQ(this->store_->ReadsAreCheap(), (!std::is_same_v<TypeParam, PostgresFactory>));
}

TYPED_TEST(JobStoreTest, HandsOutUnguessableIds) {
  // The id format and its entropy are tested in job_id_test.cpp; every store uses NewJobId.
  std::set<std::string> ids;
  for (int i = 0; i < 50; ++i) ids.insert(this->CreateJob(kT0 + i).id);
  EXPECT_EQ(ids.size(), 50u);
  for (const std::string& id : ids) EXPECT_EQ(id.size(), 1 + 2 * kJobIdRandomBytes) << id;
}

}  // namespace
}  // namespace jp::service

namespace jp::service {
namespace {

// A pack job's appended events stop at kMaxEventsPerJob, an execute job's go on to its own cap;
// a batch is all or nothing.
TYPED_TEST(JobStoreTest, TheEventCapDependsOnTheKind) {
  EXPECT_EQ(MaxEventsPerJob(JobKind::kPack), kMaxEventsPerJob);
  EXPECT_EQ(MaxEventsPerJob(JobKind::kExecute), kMaxExecuteEventsPerJob);
  EXPECT_GT(kMaxExecuteEventsPerJob, kMaxEventsPerJob);

  NewJob pack = testing_util::MakeNewJob(kT0);
  NewJob execute = testing_util::MakeNewJob(kT0 + 1, "{\"plan_job\":\"j1\"}");
  execute.kind = JobKind::kExecute;
  ASSERT_TRUE(this->store_->Create(pack, 0).ok());
  ASSERT_TRUE(this->store_->Create(execute, 0).ok());
  const Job p = this->ClaimOne("w1");
  const Job e = this->ClaimOne("w2");
  ASSERT_EQ(p.kind, JobKind::kPack);
  ASSERT_EQ(e.kind, JobKind::kExecute);

  std::vector<JobStore::NewEvent> batch(500, {"segment", "{}"});
  auto fill = [&](const Job& job, const std::string& worker, int batches) {
    Result<std::int64_t> last = this->store_->AppendEvents(job.id, worker, batch, kT0);
    for (int i = 1; i < batches && last.ok(); ++i) {
      last = this->store_->AppendEvents(job.id, worker, batch, kT0);
    }
    return last;
  };
  // 2 status events + 3 x 500 appended: the next 500 would pass 2000.
  ASSERT_TRUE(fill(p, "w1", 3).ok());
  Result<std::int64_t> over = this->store_->AppendEvents(p.id, "w1", batch, kT0);
  EXPECT_EQ(over.status().code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(this->GetJob(p.id).event_seq, 1502);  // nothing of the refused batch
  EXPECT_TRUE(this->store_->AppendEvent(p.id, "w1", "best", "{}", kT0).ok());

  Result<std::int64_t> last = fill(e, "w2", 5);
  ASSERT_TRUE(last.ok()) << last.status().ToString();
  EXPECT_EQ(*last, 2502);
  auto events = this->store_->ReadEvents(e.id, 2500, 10);
  ASSERT_TRUE(events.ok());
  ASSERT_EQ(events->size(), 2u);
  EXPECT_EQ((*events)[1].seq, 2502);
  EXPECT_EQ((*events)[1].type, "segment");

  EXPECT_EQ(this->store_->AppendEvents(e.id, "w2", {}, kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(
      this->store_->AppendEvents(e.id, "w2", {{"ok", "{}"}, {"status", "{}"}}, kT0).status().code(),
      StatusCode::kInvalidArgument);
  EXPECT_EQ(this->GetJob(e.id).event_seq, 2502);
}

}  // namespace
}  // namespace jp::service

namespace jp::service {
namespace {

constexpr char kCallbackUrl[] = "https://wms.example.com/hooks/jampacker";

template <typename Factory>
class CallbackStoreTest : public JobStoreTest<Factory> {
 protected:
  Job CreateWithCallback(std::int64_t now = kT0) {
    NewJob job = testing_util::MakeNewJob(now);
    job.callback_url = kCallbackUrl;
    auto r = this->store_->Create(job, 0);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() ? r->job : Job{};
  }
  std::optional<CallbackDelivery> Claim(std::int64_t now, const std::string& deliverer = "d1",
                                        std::int64_t lease = 1000) {
    auto r = this->store_->ClaimCallback(deliverer, lease, now);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() ? *r : std::nullopt;
  }
  std::vector<JobEvent> CallbackEvents(const std::string& id) {
    auto events = this->store_->ReadEvents(id, 0, kMaxEventPage);
    EXPECT_TRUE(events.ok()) << events.status().ToString();
    std::vector<JobEvent> out;
    for (JobEvent& e : events.ok() ? *events : std::vector<JobEvent>{}) {
      if (e.type == "callback") out.push_back(std::move(e));
    }
    return out;
  }
};
TYPED_TEST_SUITE(CallbackStoreTest, Stores, StoreNames);

// Due once the job finishes, hidden while claimed, retried when asked, ended when recorded
// without a next attempt; the events do not change the job's version (its document).
TYPED_TEST(CallbackStoreTest, ADeliveryIsDueFromFinishToItsLastRecordedAttempt) {
  const Job created = this->CreateWithCallback();
  this->CreateJob(kT0 + 1);             // no callback: never claimed
  EXPECT_FALSE(this->Claim(kT0 + 10));  // queued: not due yet
  const Job running = this->ClaimOne("w1", 1000, kT0 + 20);
  ASSERT_EQ(running.id, created.id);
  EXPECT_FALSE(this->Claim(kT0 + 30));
  ASSERT_TRUE(
      this->store_->Finish(created.id, "w1", JobStatus::kSucceeded, "{}", "", kT0 + 40).ok());
  const Job finished = this->GetJob(created.id);

  std::optional<CallbackDelivery> first = this->Claim(kT0 + 50);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->job_id, created.id);
  EXPECT_EQ(first->url, kCallbackUrl);
  EXPECT_EQ(first->attempts, 0);
  EXPECT_EQ(first->finished_at_ms, kT0 + 40);
  EXPECT_FALSE(this->Claim(kT0 + 60, "d2"));  // claimed by d1 until kT0 + 1050

  auto seq = this->store_->RecordCallbackAttempt(created.id, "d1", "{\"attempt\":1}", kT0 + 5000,
                                                 kT0 + 70);
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  EXPECT_EQ(*seq, finished.event_seq + 1);
  const Job after = this->GetJob(created.id);
  EXPECT_EQ(after.version, finished.version);
  EXPECT_EQ(after.event_seq, *seq);
  EXPECT_FALSE(this->Claim(kT0 + 4999));
  std::optional<CallbackDelivery> second = this->Claim(kT0 + 5000, "d2");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->attempts, 1);
  ASSERT_TRUE(
      this->store_
          ->RecordCallbackAttempt(created.id, "d2", "{\"attempt\":2}", std::nullopt, kT0 + 5010)
          .ok());
  EXPECT_FALSE(this->Claim(kT0 + 1'000'000));
  EXPECT_EQ(this->store_->RecordCallbackAttempt(created.id, "d2", "{}", std::nullopt, kT0 + 5020)
                .status()
                .code(),
            StatusCode::kFailedPrecondition);

  std::vector<JobEvent> events = this->CallbackEvents(created.id);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].payload, "{\"attempt\":1}");
  EXPECT_EQ(events[0].at_ms, kT0 + 70);
  EXPECT_EQ(events[1].payload, "{\"attempt\":2}");
}

// A cancel before the start and a recovery that gives up finish jobs without Finish: their
// deliveries are due too, the earliest first.
TYPED_TEST(CallbackStoreTest, EveryWayOfFinishingMakesTheDeliveryDue) {
  const Job abandoned = this->CreateWithCallback(kT0);
  const Job canceled = this->CreateWithCallback(kT0 + 1);
  this->ClaimOne("w1", 100, kT0 + 2);  // the older one
  ASSERT_TRUE(this->store_->RequestCancel(canceled.id, kT0 + 3).ok());
  ASSERT_TRUE(this->store_->RecoverExpired(kT0 + 500, 1).ok());  // out of attempts: failed
  ASSERT_EQ(this->GetJob(abandoned.id).status, JobStatus::kFailed);

  std::optional<CallbackDelivery> a = this->Claim(kT0 + 600);
  std::optional<CallbackDelivery> b = this->Claim(kT0 + 600);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->job_id, canceled.id);  // finished at kT0 + 3
  EXPECT_EQ(b->job_id, abandoned.id);
  EXPECT_FALSE(this->Claim(kT0 + 600));
}

// A claim that is never recorded (its deliverer died) is due again when its lease runs out; the
// late deliverer can no longer record.
TYPED_TEST(CallbackStoreTest, AnUnrecordedClaimRunsOutAndPassesOn) {
  const Job job = this->CreateWithCallback();
  this->ClaimOne("w1", 1000, kT0);
  ASSERT_TRUE(this->store_->Finish(job.id, "w1", JobStatus::kFailed, "", "no", kT0 + 1).ok());
  ASSERT_TRUE(this->Claim(kT0 + 2, "d1", 100));
  EXPECT_FALSE(this->Claim(kT0 + 101, "d2"));
  std::optional<CallbackDelivery> again = this->Claim(kT0 + 102, "d2");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->attempts, 0);
  EXPECT_EQ(
      this->store_->RecordCallbackAttempt(job.id, "d1", "{}", kT0 + 9, kT0 + 103).status().code(),
      StatusCode::kFailedPrecondition);
  EXPECT_TRUE(this->store_->RecordCallbackAttempt(job.id, "d2", "{}", kT0 + 9, kT0 + 103).ok());
  EXPECT_EQ(this->CallbackEvents(job.id).size(), 1u);
}

// kMaxCallbackAttempts ends a delivery whatever the deliverer asks; deleting the job drops it.
TYPED_TEST(CallbackStoreTest, DeliveriesAreBoundedAndGoWithTheirJob) {
  const Job bounded = this->CreateWithCallback(kT0);
  const Job deleted = this->CreateWithCallback(kT0 + 1);
  ASSERT_TRUE(this->store_->RequestCancel(bounded.id, kT0 + 2).ok());
  ASSERT_TRUE(this->store_->RequestCancel(deleted.id, kT0 + 3).ok());
  ASSERT_TRUE(this->store_->Delete(deleted.id).ok());
  std::int64_t now = kT0 + 10;
  for (int attempt = 1; attempt <= kMaxCallbackAttempts; ++attempt, ++now) {
    std::optional<CallbackDelivery> d = this->Claim(now);
    ASSERT_TRUE(d) << "attempt " << attempt;
    EXPECT_EQ(d->job_id, bounded.id);
    EXPECT_EQ(d->attempts, attempt - 1);
    ASSERT_TRUE(this->store_->RecordCallbackAttempt(bounded.id, "d1", "{}", now, now).ok());
  }
  EXPECT_FALSE(this->Claim(now + 1'000'000));
  EXPECT_EQ(this->CallbackEvents(bounded.id).size(),
            static_cast<std::size_t>(kMaxCallbackAttempts));
  EXPECT_EQ(this->store_->RecordCallbackAttempt(deleted.id, "d1", "{}", std::nullopt, now)
                .status()
                .code(),
            StatusCode::kNotFound);
}

TYPED_TEST(CallbackStoreTest, TheFrontValidatesCallbackCalls) {
  const Job job = this->CreateWithCallback();
  auto& store = *this->store_;
  EXPECT_EQ(store.ClaimCallback("", 1000, kT0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store.ClaimCallback("d1", 0, kT0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store.RecordCallbackAttempt(job.id, "", "{}", std::nullopt, kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(store.RecordCallbackAttempt(job.id, "d1", "{\n}", std::nullopt, kT0).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(store.RecordCallbackAttempt("", "d1", "{}", std::nullopt, kT0).status().code(),
            StatusCode::kNotFound);
  // Not finished, so not claimed: nothing to record.
  EXPECT_EQ(store.RecordCallbackAttempt(job.id, "d1", "{}", std::nullopt, kT0).status().code(),
            StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace jp::service
