// A full disk under the SQLite job store (sqlite_db.cpp's error mapping): a VFS shim over the
// default one fails writes with SQLITE_FULL, at once or after N writes. Every store write then
// fails as kUnavailable (retryable: HTTP 503 + Retry-After, handlers_dispatch.cpp), reads keep
// working, nothing half-written shows, and once space returns the same store works on and the
// database passes PRAGMA integrity_check, also after reopening.
#include <atomic>
#include <cstring>
#include <string>

#include <sqlite3.h>

#include <gtest/gtest.h>

#include "service/store/sqlite_db.h"
#include "service/store/sqlite_job_store.h"
#include "store_test_util.h"

namespace jp::service {
namespace {

using testing_util::MakeNewJob;
using testing_util::ScratchDb;

constexpr std::int64_t kT0 = 1'700'000'000'000;

// The disk: writes left before it is full (negative: never full).
std::atomic<long> g_writes_left{-1};

// The shim: every file is the default VFS's file behind our method table; only xWrite differs.
struct ShimFile {
  sqlite3_file base;   // pMethods: kShimMethods
  sqlite3_file* real;  // the default VFS's file, allocated right after this struct
};
sqlite3_vfs* g_real_vfs = nullptr;

sqlite3_file* Real(sqlite3_file* f) { return reinterpret_cast<ShimFile*>(f)->real; }

int ShimWrite(sqlite3_file* f, const void* data, int amount, sqlite3_int64 offset) {
  long left = g_writes_left.load();
  while (left >= 0) {
    if (left == 0) return SQLITE_FULL;
    if (g_writes_left.compare_exchange_weak(left, left - 1)) break;
  }
  return Real(f)->pMethods->xWrite(Real(f), data, amount, offset);
}

int ShimClose(sqlite3_file* f) { return Real(f)->pMethods->xClose(Real(f)); }
int ShimRead(sqlite3_file* f, void* out, int amount, sqlite3_int64 offset) {
  return Real(f)->pMethods->xRead(Real(f), out, amount, offset);
}
int ShimTruncate(sqlite3_file* f, sqlite3_int64 size) {
  return Real(f)->pMethods->xTruncate(Real(f), size);
}
int ShimSync(sqlite3_file* f, int flags) { return Real(f)->pMethods->xSync(Real(f), flags); }
int ShimFileSize(sqlite3_file* f, sqlite3_int64* size) {
  return Real(f)->pMethods->xFileSize(Real(f), size);
}
int ShimLock(sqlite3_file* f, int level) { return Real(f)->pMethods->xLock(Real(f), level); }
int ShimUnlock(sqlite3_file* f, int level) { return Real(f)->pMethods->xUnlock(Real(f), level); }
int ShimCheckReservedLock(sqlite3_file* f, int* out) {
  return Real(f)->pMethods->xCheckReservedLock(Real(f), out);
}
int ShimFileControl(sqlite3_file* f, int op, void* arg) {
  return Real(f)->pMethods->xFileControl(Real(f), op, arg);
}
int ShimSectorSize(sqlite3_file* f) { return Real(f)->pMethods->xSectorSize(Real(f)); }
int ShimDeviceCharacteristics(sqlite3_file* f) {
  return Real(f)->pMethods->xDeviceCharacteristics(Real(f));
}
int ShimShmMap(sqlite3_file* f, int region, int size, int extend, void volatile** out) {
  return Real(f)->pMethods->xShmMap(Real(f), region, size, extend, out);
}
int ShimShmLock(sqlite3_file* f, int offset, int n, int flags) {
  return Real(f)->pMethods->xShmLock(Real(f), offset, n, flags);
}
void ShimShmBarrier(sqlite3_file* f) { Real(f)->pMethods->xShmBarrier(Real(f)); }
int ShimShmUnmap(sqlite3_file* f, int delete_flag) {
  return Real(f)->pMethods->xShmUnmap(Real(f), delete_flag);
}
int ShimFetch(sqlite3_file* f, sqlite3_int64 offset, int amount, void** out) {
  return Real(f)->pMethods->xFetch(Real(f), offset, amount, out);
}
int ShimUnfetch(sqlite3_file* f, sqlite3_int64 offset, void* p) {
  return Real(f)->pMethods->xUnfetch(Real(f), offset, p);
}

const sqlite3_io_methods kShimMethods = {
    3,
    ShimClose,
    ShimRead,
    ShimWrite,
    ShimTruncate,
    ShimSync,
    ShimFileSize,
    ShimLock,
    ShimUnlock,
    ShimCheckReservedLock,
    ShimFileControl,
    ShimSectorSize,
    ShimDeviceCharacteristics,
    ShimShmMap,
    ShimShmLock,
    ShimShmBarrier,
    ShimShmUnmap,
    ShimFetch,
    ShimUnfetch,
};

int ShimOpen(sqlite3_vfs*, const char* name, sqlite3_file* f, int flags, int* out_flags) {
  auto* shim = reinterpret_cast<ShimFile*>(f);
  shim->real = reinterpret_cast<sqlite3_file*>(shim + 1);
  shim->base.pMethods = nullptr;
  int rc = g_real_vfs->xOpen(g_real_vfs, name, shim->real, flags, out_flags);
  // Only a file the default VFS opened has methods to forward to (and then must be closed).
  if (shim->real->pMethods) shim->base.pMethods = &kShimMethods;
  return rc;
}

// Installs the shim as the default VFS for the test's lifetime (every connection the store
// opens then goes through it).
class FullDiskTest : public ::testing::Test {
 protected:
  void SetUp() override {
    g_real_vfs = sqlite3_vfs_find(nullptr);
    ASSERT_NE(g_real_vfs, nullptr);
    ASSERT_GE(g_real_vfs->iVersion, 3);
    std::memcpy(&vfs_, g_real_vfs, sizeof vfs_);
    vfs_.zName = "jp-full-disk";
    vfs_.szOsFile = static_cast<int>(sizeof(ShimFile)) + g_real_vfs->szOsFile;
    vfs_.xOpen = ShimOpen;
    vfs_.pAppData = nullptr;
    ASSERT_EQ(sqlite3_vfs_register(&vfs_, 1), SQLITE_OK);
    g_writes_left = -1;
  }
  void TearDown() override {
    g_writes_left = -1;
    sqlite3_vfs_unregister(&vfs_);
    sqlite3_vfs_register(g_real_vfs, 1);
  }

  static std::string IntegrityCheck(const std::string& path) {
    sqlite3* db = nullptr;
    std::string out = "cannot open";
    if (sqlite3_open(path.c_str(), &db) == SQLITE_OK) {
      sqlite3_stmt* stmt = nullptr;
      sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &stmt, nullptr);
      out = sqlite3_step(stmt) == SQLITE_ROW
                ? reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0))
                : std::string(sqlite3_errmsg(db));
      sqlite3_finalize(stmt);
    }
    sqlite3_close(db);
    return out;
  }

  static std::int64_t Total(JobStore& store) {
    Result<JobCounts> c = store.Counts();
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    return c.ok() ? c->queued + c->running + c->succeeded + c->failed + c->canceled : -1;
  }

  sqlite3_vfs vfs_{};
};

TEST(SqliteErrorTest, AFullDiskIsRetryableAndSaysSo) {
  Status full = SqliteError(nullptr, SQLITE_FULL, "execute");
  EXPECT_EQ(full.code(), StatusCode::kUnavailable);
  EXPECT_NE(full.message().find("disk is full"), std::string::npos) << full.message();
  EXPECT_EQ(SqliteError(nullptr, SQLITE_BUSY, "x").code(), StatusCode::kUnavailable);
  EXPECT_EQ(SqliteError(nullptr, SQLITE_IOERR_WRITE, "x").code(), StatusCode::kInternal);
  EXPECT_EQ(SqliteError(nullptr, SQLITE_CORRUPT, "x").code(), StatusCode::kInternal);
}

TEST_F(FullDiskTest, WritesFailRetryablyWhileFullAndTheStoreRecovers) {
  ScratchDb db;
  auto opened = SqliteJobStore::Open(db.path());
  ASSERT_TRUE(opened.ok()) << opened.status().ToString();
  SqliteJobStore& store = **opened;
  Result<CreateResult> before = store.Create(MakeNewJob(kT0, "{\"a\":1}", "k1"), 0);
  ASSERT_TRUE(before.ok());
  ASSERT_TRUE(store.Create(MakeNewJob(kT0, "{\"a\":2}", "k2"), 0).ok());
  Result<std::optional<Job>> running = store.ClaimNext("w", 10'000, kT0);
  ASSERT_TRUE(running.ok() && running->has_value());

  g_writes_left = 0;  // the disk is full
  Result<CreateResult> refused = store.Create(MakeNewJob(kT0, "{\"a\":3}", "k3"), 0);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kUnavailable) << refused.status().ToString();
  EXPECT_NE(refused.status().message().find("disk is full"), std::string::npos);
  Status finish =
      store.Finish((*running)->id, "w", JobStatus::kSucceeded, "{\"plan\":1}", "", kT0 + 1);
  EXPECT_EQ(finish.code(), StatusCode::kUnavailable) << finish.ToString();
  EXPECT_EQ(store.ClaimNext("w2", 10'000, kT0).status().code(), StatusCode::kUnavailable);
  // Reads need no space.
  Result<Job> read = store.Get((*running)->id);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->status, JobStatus::kRunning);  // the refused Finish changed nothing
  EXPECT_TRUE(store.Get(before->job.id).ok());
  EXPECT_EQ(Total(store), 2);

  g_writes_left = -1;  // space is back: the same store, no reopen
  ASSERT_TRUE(
      store.Finish((*running)->id, "w", JobStatus::kSucceeded, "{\"plan\":1}", "", kT0 + 2).ok());
  Result<CreateResult> retried = store.Create(MakeNewJob(kT0, "{\"a\":3}", "k3"), 0);
  ASSERT_TRUE(retried.ok()) << retried.status().ToString();
  EXPECT_TRUE(retried->created);  // the refused attempt left nothing behind
  EXPECT_EQ(Total(store), 3);
  EXPECT_EQ(IntegrityCheck(db.path()), "ok");
}

// Full after every possible number of writes into a Create, a claim and a Finish: each call
// either succeeds or fails as kUnavailable, a failed call leaves no trace, and after space
// returns the store carries on and the file is intact, also when reopened.
TEST_F(FullDiskTest, FullAfterAnyWriteLeavesAConsistentDatabase) {
  ScratchDb db;
  std::int64_t jobs = 0;
  int refused = 0;  // budgets at which the Create failed, to show both outcomes were reached
  for (long budget = 0; budget < 40; ++budget) {
    SCOPED_TRACE("writes before the disk is full: " + std::to_string(budget));
    {
      auto opened = SqliteJobStore::Open(db.path());
      ASSERT_TRUE(opened.ok()) << opened.status().ToString();
      SqliteJobStore& store = **opened;
      g_writes_left = budget;
      const std::string key = "key-" + std::to_string(budget);
      Result<CreateResult> created =
          store.Create(MakeNewJob(kT0, "{\"n\":" + std::to_string(budget) + "}", key), 0);
      if (!created.ok()) {
        EXPECT_EQ(created.status().code(), StatusCode::kUnavailable) << created.status().ToString();
        ++refused;
      }
      Result<std::optional<Job>> claimed = store.ClaimNext("w", 10'000, kT0);
      if (!claimed.ok()) EXPECT_EQ(claimed.status().code(), StatusCode::kUnavailable);
      if (claimed.ok() && claimed->has_value()) {
        Status s = store.Finish((*claimed)->id, "w", JobStatus::kSucceeded, "{}", "", kT0 + 1);
        if (!s.ok()) EXPECT_EQ(s.code(), StatusCode::kUnavailable) << s.ToString();
      }
      g_writes_left = -1;
      if (created.ok()) ++jobs;
      EXPECT_EQ(Total(store), jobs);
      // Once space is back a retry of the same key gives one job, whatever happened before.
      Result<CreateResult> again =
          store.Create(MakeNewJob(kT0, "{\"n\":" + std::to_string(budget) + "}", key), 0);
      ASSERT_TRUE(again.ok()) << again.status().ToString();
      EXPECT_EQ(again->created, !created.ok());
      if (created.ok()) EXPECT_EQ(again->job.id, created->job.id);
      if (!created.ok()) ++jobs;
      EXPECT_EQ(Total(store), jobs);
    }
    EXPECT_EQ(IntegrityCheck(db.path()), "ok");
    auto reopened = SqliteJobStore::Open(db.path());
    ASSERT_TRUE(reopened.ok()) << reopened.status().ToString();
    EXPECT_EQ(Total(**reopened), jobs);
  }
  EXPECT_GT(refused, 0);
  EXPECT_LT(refused, 40);
}

}  // namespace
}  // namespace jp::service
