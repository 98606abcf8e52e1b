// The durable SessionStore: tables `sessions` and `session_events` in the job database's file
// (WAL, synchronous=FULL: an answered arrival survives a crash or power loss), on a connection
// of its own. Its schema is versioned apart from the jobs' (PRAGMA user_version is theirs): the
// row ('sessions', N) of table `schema_versions`, migrated step by step on open in one
// transaction, refusing a database written by a newer build. Writes are rare next to a
// decision (one per arrival), so they are serialised on the one connection, without the job
// store's group commit.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "service/store/session_store.h"
#include "service/store/sqlite_db.h"

namespace jp::service {

inline constexpr int kSessionSchemaVersion = 2;

class SqliteSessionStore final : public SessionStore {
 public:
  static Result<std::unique_ptr<SqliteSessionStore>> Open(const std::string& path,
                                                          Env& env = RealEnv());

 private:
  SqliteSessionStore(Env& env, std::unique_ptr<SqliteConnection> conn)
      : SessionStore(env), conn_(std::move(conn)) {}
  Result<SessionRecord> DoCreate(const std::string& order_json, std::int64_t now_ms,
                                 std::int64_t max_open, const std::string& owner) override;
  Result<SessionRecord> DoGet(const std::string& id) override;
  Result<std::string> DoOwnerOf(const std::string& id) override;
  Status DoAppend(const std::string& id, const SessionEvent& event, bool close) override;
  Status DoClose(const std::string& id, std::int64_t now_ms) override;
  Status DoDelete(const std::string& id) override;
  Result<std::int64_t> DoCountOpen() override;

  // Runs `body` in BEGIN IMMEDIATE ... COMMIT (ROLLBACK when it fails); caller holds mu_.
  template <typename F>
  Status InTransaction(F&& body);

  std::mutex mu_;  // guards conn_
  std::unique_ptr<SqliteConnection> conn_;
};

// Brings the session tables to kSessionSchemaVersion (exposed for the migration test).
Status MigrateSessionSchema(SqliteConnection& conn);

}  // namespace jp::service
