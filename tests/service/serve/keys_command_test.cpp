// `jampacker keys`: create prints a key that the store knows only by its digest, list and
// revoke (by id or name), and the refusals with their exit codes. Covers keys_command.cpp (the
// server side of keys is in tests/e2e/test_keys.py).
#include "service/serve/keys_command.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "service/http/auth.h"
#include "service/store/sqlite_key_store.h"
#include "tests/service/store/store_test_util.h"

namespace jp::service {
namespace {

using testing_util::ScratchDb;

// RunKeys with stdout captured.
int RunCaptured(const std::vector<std::string>& args, std::string* out = nullptr) {
  ::testing::internal::CaptureStdout();
  int code = RunKeys(args);
  std::string text = ::testing::internal::GetCapturedStdout();
  if (out) *out = text;
  return code;
}

TEST(KeysCommand, CreatePrintsAKeyOnceAndStoresOnlyItsDigest) {
  ScratchDb db;
  std::string out;
  ASSERT_EQ(
      RunCaptured({"create", "--name", "line-1", "--scope", "orders", "--db", db.path()}, &out), 0);
  ASSERT_EQ(out.size(), 69u) << out;  // the key and a newline
  const std::string key = out.substr(0, 68);
  auto keys = SqliteKeyStore::Open(db.path());
  ASSERT_TRUE(keys.ok());
  Result<ApiKeyRecord> found = (*keys)->FindByHash(ApiKeyDigest(key));
  ASSERT_TRUE(found.ok()) << found.status().ToString();
  EXPECT_EQ(found->name, "line-1");
  EXPECT_EQ(found->scope, KeyScope::kOrders);
  EXPECT_TRUE(found->active());

  ASSERT_EQ(RunCaptured({"list", "--db", db.path(), "--json"}, &out), 0);
  EXPECT_NE(out.find(found->id), std::string::npos);
  EXPECT_EQ(out.find(key), std::string::npos) << "a key is never shown again";
}

TEST(KeysCommand, RevokeByIdOrByName) {
  ScratchDb db;
  ASSERT_EQ(RunCaptured({"create", "--name", "a", "--scope", "admin", "--db", db.path()}), 0);
  ASSERT_EQ(
      RunCaptured({"create", "--name", "b", "--scope", "orders", "--db", db.path(), "--json"}), 0);
  auto keys = SqliteKeyStore::Open(db.path());
  ASSERT_TRUE(keys.ok());
  std::vector<ApiKeyRecord> all = *(*keys)->List();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].scope, KeyScope::kAdmin);
  EXPECT_EQ(RunCaptured({"revoke", all[0].id, "--db", db.path()}), 0);
  EXPECT_EQ(RunCaptured({"revoke", "b", "--db", db.path()}), 0);
  all = *(*keys)->List();
  EXPECT_FALSE(all[0].active());
  EXPECT_FALSE(all[1].active());
  EXPECT_EQ(RunCaptured({"revoke", "b", "--db", db.path()}), 2)
      << "no active key is named b any more";
  EXPECT_EQ(RunCaptured({"revoke", all[1].id, "--db", db.path()}), 0) << "by id: a no-op";
}

TEST(KeysCommand, BadArgumentsAreExit2) {
  ScratchDb db;
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{},
                                             {"rotate", "--db", db.path()},
                                             {"create", "--scope", "orders", "--db", db.path()},
                                             {"create", "--name", "x", "--db", db.path()},
                                             {"create", "--name", "x", "--scope", "root"},
                                             {"create", "--name", "a b", "--scope", "orders"},
                                             {"list", "extra", "--db", db.path()},
                                             {"revoke", "--db", db.path()},
                                             {"revoke", "knope", "--db", db.path()},
                                             {"list", "--nope"}}) {
    EXPECT_EQ(RunCaptured(args), 2) << ::testing::PrintToString(args);
  }
  EXPECT_EQ(RunCaptured({"--help"}), 0);
  EXPECT_EQ(RunCaptured({"list", "--db", "/nonexistent-dir/for/sure/x.db"}), 1);
}

}  // namespace
}  // namespace jp::service
