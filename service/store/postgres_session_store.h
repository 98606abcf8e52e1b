// The SessionStore beside PostgresJobStore: tables `sessions` and `session_events` in the same
// schema, versioned as component 'sessions' of its schema_versions table. Semantics as
// SqliteSessionStore's (session_store.h); Append's conditional UPDATE locks the session's row,
// so of two replicas appending the same seq exactly one wins. The open-session cap is exact
// across replicas (Create takes a transaction-scoped advisory lock when it has one).
#pragma once

#include <memory>
#include <string>

#include "service/store/postgres_db.h"
#include "service/store/session_store.h"

namespace jp::service {

inline constexpr int kPostgresSessionSchemaVersion = 1;

class PostgresSessionStore final : public SessionStore {
 public:
  static Result<std::unique_ptr<PostgresSessionStore>> Open(const std::string& url,
                                                            Env& env = RealEnv(),
                                                            int connections = 4);

 private:
  PostgresSessionStore(Env& env, std::unique_ptr<PgPool> pool)
      : SessionStore(env), pool_(std::move(pool)) {}
  Result<SessionRecord> DoCreate(const std::string& order_json, std::int64_t now_ms,
                                 std::int64_t max_open, const std::string& owner) override;
  Result<SessionRecord> DoGet(const std::string& id) override;
  Result<std::string> DoOwnerOf(const std::string& id) override;
  Status DoAppend(const std::string& id, const SessionEvent& event, bool close) override;
  Status DoClose(const std::string& id, std::int64_t now_ms) override;
  Status DoDelete(const std::string& id) override;
  Result<std::int64_t> DoCountOpen() override;

  std::unique_ptr<PgPool> pool_;
};

}  // namespace jp::service
