// The durable KeyStore: table `api_keys` in the job database's file (WAL, synchronous=FULL), on a
// connection of its own, versioned as the cells are (row ('keys', N) of `schema_versions`). The
// server reads it once per request, the CLI writes it: `jampacker keys create --db X` and a
// running `serve --db X` see the same keys, a revocation at once.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "service/store/key_store.h"
#include "service/store/sqlite_db.h"

namespace jp::service {

inline constexpr int kKeySchemaVersion = 1;

class SqliteKeyStore final : public KeyStore {
 public:
  static Result<std::unique_ptr<SqliteKeyStore>> Open(const std::string& path,
                                                      Env& env = RealEnv());

 private:
  SqliteKeyStore(Env& env, std::unique_ptr<SqliteConnection> conn)
      : KeyStore(env), conn_(std::move(conn)) {}
  Result<ApiKeyRecord> DoCreate(const ApiKeyRecord& key) override;
  Result<ApiKeyRecord> DoFindByHash(const std::string& key_sha256) override;
  Result<std::vector<ApiKeyRecord>> DoList() override;
  Result<ApiKeyRecord> DoRevoke(const std::string& id, std::int64_t now_ms) override;

  // Rows of api_keys after `tail` ("WHERE ...", "ORDER BY ..."); caller holds mu_.
  Result<std::vector<ApiKeyRecord>> Query(const std::string& tail, const std::string& param);

  std::mutex mu_;  // guards conn_
  std::unique_ptr<SqliteConnection> conn_;
};

// Brings the key table to kKeySchemaVersion (exposed for the migration test).
Status MigrateKeySchema(SqliteConnection& conn);

}  // namespace jp::service
