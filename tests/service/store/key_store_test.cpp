// One suite, run against every KeyStore implementation (memory, SQLite, PostgreSQL when
// JP_TEST_POSTGRES_URL is set): create, find by digest, list, revoke and
// the bounds. Covers key_store.cpp, memory_key_store.cpp and sqlite_key_store.cpp; the
// SQLite-only promises (shared file, reopen, schema version) are at the end.
#include "service/store/key_store.h"

#include <memory>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "service/store/memory_key_store.h"
#include "service/store/postgres_key_store.h"
#include "service/store/sqlite_db.h"
#include "service/store/sqlite_job_store.h"
#include "service/store/sqlite_key_store.h"
#include "store_test_util.h"

namespace jp::service {
namespace {

using testing_util::ScratchDb;

constexpr std::int64_t kT0 = 1'700'000'000'000;

// A distinct valid digest per n (the store never computes one).
std::string Digest(int n) {
  std::string hex = std::to_string(n);
  return std::string(64 - hex.size(), 'a') + hex;
}

using MemoryFactory = testing_util::MemoryFactoryOf<KeyStore, MemoryKeyStore>;
using SqliteFactory = testing_util::SqliteFactoryOf<KeyStore, SqliteKeyStore>;
using PostgresFactory = testing_util::PostgresFactoryOf<KeyStore, PostgresKeyStore, MemoryKeyStore>;

template <typename Factory>
class KeyStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string why = testing_util::SkipReason<Factory>(); !why.empty()) GTEST_SKIP() << why;
    store_ = factory_.Make();
  }
  Factory factory_;
  std::unique_ptr<KeyStore> store_;
};

using Stores = ::testing::Types<MemoryFactory, SqliteFactory, PostgresFactory>;
using testing_util::StoreNames;
TYPED_TEST_SUITE(KeyStoreTest, Stores, StoreNames);

TYPED_TEST(KeyStoreTest, CreateThenFindByDigestAndList) {
  Result<ApiKeyRecord> made = this->store_->Create("line-1", KeyScope::kOrders, Digest(1), kT0);
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  EXPECT_EQ(made->id.size(), 33u);
  EXPECT_EQ(made->id[0], 'k');
  EXPECT_TRUE(made->active());
  Result<ApiKeyRecord> admin = this->store_->Create("ops", KeyScope::kAdmin, Digest(2), kT0 + 1);
  ASSERT_TRUE(admin.ok());

  Result<ApiKeyRecord> found = this->store_->FindByHash(Digest(1));
  ASSERT_TRUE(found.ok()) << found.status().ToString();
  EXPECT_EQ(found->id, made->id);
  EXPECT_EQ(found->name, "line-1");
  EXPECT_EQ(found->scope, KeyScope::kOrders);
  EXPECT_EQ(found->key_sha256, Digest(1));
  EXPECT_EQ(found->created_at_ms, kT0);
  EXPECT_EQ(this->store_->FindByHash(Digest(2))->scope, KeyScope::kAdmin);
  EXPECT_EQ(this->store_->FindByHash(Digest(3)).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->FindByHash("not a digest").status().code(), StatusCode::kNotFound);

  Result<std::vector<ApiKeyRecord>> all = this->store_->List();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].id, made->id) << "oldest first";
  EXPECT_EQ((*all)[1].id, admin->id);
}

TYPED_TEST(KeyStoreTest, ARevokedKeyIsStillFoundButNoLongerActive) {
  std::string id = this->store_->Create("a", KeyScope::kOrders, Digest(1), kT0)->id;
  Result<ApiKeyRecord> revoked = this->store_->Revoke(id, kT0 + 5);
  ASSERT_TRUE(revoked.ok()) << revoked.status().ToString();
  EXPECT_EQ(revoked->revoked_at_ms, kT0 + 5);
  EXPECT_FALSE(this->store_->FindByHash(Digest(1))->active());
  EXPECT_EQ(this->store_->Revoke(id, kT0 + 9)->revoked_at_ms, kT0 + 5) << "revoked for good";
  EXPECT_EQ(this->store_->Revoke("knope", kT0).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(this->store_->Revoke(id, 0).status().code(), StatusCode::kInvalidArgument);
  // Its name is free again; the digest is not (a key is never reused).
  EXPECT_TRUE(this->store_->Create("a", KeyScope::kOrders, Digest(2), kT0).ok());
  EXPECT_EQ(this->store_->Create("b", KeyScope::kOrders, Digest(1), kT0).status().code(),
            StatusCode::kAlreadyExists);
  EXPECT_EQ(this->store_->List()->size(), 2u);
}

TYPED_TEST(KeyStoreTest, NamesAreBoundedAndUniqueAmongActiveKeys) {
  EXPECT_TRUE(this->store_->Create("ok.name_1-x", KeyScope::kOrders, Digest(1), kT0).ok());
  EXPECT_EQ(this->store_->Create("ok.name_1-x", KeyScope::kAdmin, Digest(2), kT0).status().code(),
            StatusCode::kAlreadyExists);
  for (const std::string& bad :
       {std::string(), std::string(kMaxKeyNameBytes + 1, 'n'), std::string("has space"),
        std::string("quote\""), std::string("nl\n")}) {
    EXPECT_EQ(this->store_->Create(bad, KeyScope::kOrders, Digest(3), kT0).status().code(),
              StatusCode::kInvalidArgument)
        << bad;
  }
  EXPECT_TRUE(
      this->store_->Create(std::string(kMaxKeyNameBytes, 'n'), KeyScope::kOrders, Digest(4), kT0)
          .ok());
  for (const std::string& bad_digest :
       {std::string(), Digest(5).substr(1), std::string(64, 'A'), std::string(64, 'g')}) {
    EXPECT_EQ(this->store_->Create("d", KeyScope::kOrders, bad_digest, kT0).status().code(),
              StatusCode::kInvalidArgument);
  }
}

TYPED_TEST(KeyStoreTest, AtMostMaxActiveKeysAndRevokingFreesAPlace) {
  std::string first;
  for (int i = 0; i < kMaxActiveKeys; ++i) {
    Result<ApiKeyRecord> k =
        this->store_->Create("k" + std::to_string(i), KeyScope::kOrders, Digest(i), kT0);
    ASSERT_TRUE(k.ok()) << i << ": " << k.status().ToString();
    if (i == 0) first = k->id;
  }
  Result<ApiKeyRecord> over =
      this->store_->Create("over", KeyScope::kOrders, Digest(kMaxActiveKeys), kT0);
  EXPECT_EQ(over.status().code(), StatusCode::kResourceExhausted);
  ASSERT_TRUE(this->store_->Revoke(first, kT0 + 1).ok());
  EXPECT_TRUE(this->store_->Create("over", KeyScope::kOrders, Digest(kMaxActiveKeys), kT0).ok());
}

TYPED_TEST(KeyStoreTest, IdsAreUniqueAndScopesRoundTrip) {
  std::set<std::string> ids;
  for (int i = 0; i < 50; ++i) {
    ids.insert(
        this->store_->Create("n" + std::to_string(i), KeyScope::kOrders, Digest(i), kT0)->id);
  }
  EXPECT_EQ(ids.size(), 50u);
  EXPECT_EQ(ParseKeyScope("orders"), KeyScope::kOrders);
  EXPECT_EQ(ParseKeyScope("admin"), KeyScope::kAdmin);
  EXPECT_EQ(ParseKeyScope("Admin"), std::nullopt);
  EXPECT_STREQ(KeyScopeName(KeyScope::kAdmin), "admin");
  EXPECT_STREQ(KeyScopeName(KeyScope::kOrders), "orders");
}

TEST(SqliteKeyStoreTest, KeysSurviveReopeningBesideTheJobs) {
  ScratchDb db;
  ASSERT_TRUE(SqliteJobStore::Open(db.path()).ok());
  std::string id;
  {
    auto store = SqliteKeyStore::Open(db.path());
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    id = (*store)->Create("line-1", KeyScope::kAdmin, Digest(1), kT0)->id;
  }
  auto store = SqliteKeyStore::Open(db.path());
  ASSERT_TRUE(store.ok());
  Result<ApiKeyRecord> found = (*store)->FindByHash(Digest(1));
  ASSERT_TRUE(found.ok());
  EXPECT_EQ(found->id, id);
  EXPECT_EQ(found->scope, KeyScope::kAdmin);
  // A second connection (another process: the CLI) sees a revocation at once.
  auto other = SqliteKeyStore::Open(db.path());
  ASSERT_TRUE(other.ok());
  ASSERT_TRUE((*other)->Revoke(id, kT0 + 1).ok());
  EXPECT_FALSE((*store)->FindByHash(Digest(1))->active());
}

TEST(SqliteKeyStoreTest, RefusesANewerSchema) {
  ScratchDb db;
  { ASSERT_TRUE(SqliteKeyStore::Open(db.path()).ok()); }
  {
    auto conn = SqliteConnection::Open(db.path());
    ASSERT_TRUE(conn.ok());
    ASSERT_TRUE(
        (*conn)->Exec("UPDATE schema_versions SET version = 99 WHERE component = 'keys'").ok());
  }
  EXPECT_EQ(SqliteKeyStore::Open(db.path()).status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace jp::service
