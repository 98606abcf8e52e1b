// The in-memory CellStore: SqliteCellStore's twin with identical semantics, for tests and
// `--store memory`. Nothing survives the process.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "service/store/cell_store.h"

namespace jp::service {

class MemoryCellStore final : public CellStore {
 public:
  explicit MemoryCellStore(Env& env = RealEnv()) : CellStore(env) {}

 private:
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

  using Key = std::tuple<std::string, std::int64_t, std::int64_t, std::int64_t>;
  static Key KeyOf(const ObservationKey& k) { return {k.execution_id, k.bin, k.step, k.attempt}; }

  std::mutex mu_;
  std::vector<CellRecord> cells_;  // in creation order; the index is the keyset's seq
  std::map<std::string, std::size_t> by_id_;
  std::map<Key, std::string> observations_;                                   // "" while awaited
  std::map<std::pair<std::string, std::string>, ObservationAnswer> answers_;  // (execution, key)
};

}  // namespace jp::service
