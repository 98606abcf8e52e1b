// The CellStore beside PostgresJobStore: tables `cells` and `observations` in the same schema,
// versioned as component 'cells' of its schema_versions table. Semantics as SqliteCellStore's
// (cell_store.h); an observation posted to another replica reaches a waiting worker through
// WaitObservation's bounded re-read.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "service/store/cell_store.h"
#include "service/store/postgres_db.h"

namespace jp::service {

inline constexpr int kPostgresCellSchemaVersion = 2;

class PostgresCellStore final : public CellStore {
 public:
  static Result<std::unique_ptr<PostgresCellStore>> Open(const std::string& url,
                                                         Env& env = RealEnv(), int connections = 4);

 private:
  PostgresCellStore(Env& env, std::unique_ptr<PgPool> pool)
      : CellStore(env), pool_(std::move(pool)) {}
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

  // Runs one statement on a pooled connection and hands its rows to `use`.
  Status Query(const std::string& sql, const std::vector<PgParam>& params,
               const std::function<Status(const PgRows&)>& use);

  std::unique_ptr<PgPool> pool_;
};

}  // namespace jp::service
