// The KeyStore beside PostgresJobStore: table `api_keys` in the same schema, versioned as
// component 'keys' of its schema_versions table. Semantics as SqliteKeyStore's (key_store.h):
// every replica, and `jampacker keys` pointed at the same database, sees a new key or a
// revocation at once. Create's checks and insert take turns across processes (a
// transaction-scoped advisory lock), so two racing creates cannot pass kMaxActiveKeys.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "service/store/key_store.h"
#include "service/store/postgres_db.h"

namespace jp::service {

inline constexpr int kPostgresKeySchemaVersion = 1;

class PostgresKeyStore final : public KeyStore {
 public:
  static Result<std::unique_ptr<PostgresKeyStore>> Open(const std::string& url,
                                                        Env& env = RealEnv(), int connections = 4);

 private:
  PostgresKeyStore(Env& env, std::unique_ptr<PgPool> pool)
      : KeyStore(env), pool_(std::move(pool)) {}
  Result<ApiKeyRecord> DoCreate(const ApiKeyRecord& key) override;
  Result<ApiKeyRecord> DoFindByHash(const std::string& key_sha256) override;
  Result<std::vector<ApiKeyRecord>> DoList() override;
  Result<ApiKeyRecord> DoRevoke(const std::string& id, std::int64_t now_ms) override;

  std::unique_ptr<PgPool> pool_;
};

}  // namespace jp::service
