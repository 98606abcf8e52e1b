// The durable CellStore: tables `cells` and `observations` in the job database's file (WAL,
// synchronous=FULL), on a connection of its own, versioned apart from the jobs as the sessions
// are: the row ('cells', N) of table `schema_versions`, migrated step by step on open in one
// transaction, refusing a database written by a newer build. Writes are rare (a cell, an offset
// per execution, an observation per placement), so they are serialised on the one connection.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "service/store/cell_store.h"
#include "service/store/sqlite_db.h"

namespace jp::service {

inline constexpr int kCellSchemaVersion = 3;

class SqliteCellStore final : public CellStore {
 public:
  static Result<std::unique_ptr<SqliteCellStore>> Open(const std::string& path,
                                                       Env& env = RealEnv());

 private:
  SqliteCellStore(Env& env, std::unique_ptr<SqliteConnection> conn)
      : CellStore(env), conn_(std::move(conn)) {}
  Result<CellRecord> DoCreate(const std::string& cell_json, std::int64_t now_ms,
                              const std::string& owner) override;
  Result<CellRecord> DoGet(const std::string& id) override;
  Result<std::string> DoOwnerOf(const std::string& id) override;
  Result<CellPage> DoList(int limit, const std::optional<std::string>& owner,
                          std::optional<PageCursor> after) override;
  Status DoSetOffset(const std::string& id, const CellOffset& offset, std::int64_t now_ms) override;
  Status DoDelete(const std::string& id) override;
  Status DoAwait(const ObservationKey& key, std::int64_t now_ms) override;
  Result<ObservationPosted> DoPost(const ObservationKey& key, const std::string& pose_json,
                                   std::int64_t now_ms) override;
  Result<std::optional<ObservationKey>> DoPending(const std::string& execution_id) override;
  Result<std::string> DoReadObservation(const ObservationKey& key) override;
  Status DoDeleteObservations(const std::string& execution_id) override;
  Result<bool> DoInsertAnswer(const std::string& execution_id, const std::string& key,
                              const ObservationAnswer& answer, std::int64_t now_ms) override;
  Result<std::optional<ObservationAnswer>> DoReadAnswer(const std::string& execution_id,
                                                        const std::string& key) override;

  Result<std::vector<CellRecord>> Query(const std::string& where_and_order,
                                        const std::function<void(ScopedStatement&)>& bind);

  std::mutex mu_;  // guards conn_
  std::unique_ptr<SqliteConnection> conn_;
};

// Brings the cell tables to kCellSchemaVersion (exposed for the migration test).
Status MigrateCellSchema(SqliteConnection& conn);

}  // namespace jp::service
