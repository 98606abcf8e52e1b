// The one interface behind which robot cells are kept (POST /v1/cells), with what the executor
// learns about each (its FRM offset, persisted per cell) and what live cells report (the
// measured pose of each placed box, POST /v1/executions/{id}/observations). The store never
// interprets a cell document or a pose: the HTTP layer writes them as api/ validated them.
// Implementations: SqliteCellStore (durable, in the job database's file) and MemoryCellStore (the
// in-memory twin for tests). Thread-safe. Non-virtual interface, as JobStore.
//
// Observations: the worker running a live execution marks the (bin, step, attempt) it waits for
// (Await), the HTTP route fills it in (Post), and the worker's WaitObservation returns it. In one
// process the waiter is woken at once (a condition variable); a Post made by another replica on
// the same database is seen within `poll` (a bounded re-read), so no wait is ever a fixed sleep.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/model/status.h"
#include "service/common/env.h"
#include "service/store/page_token.h"

namespace jp::service {

// Cell ids: "c" + 32 hex digits from the Env's secure random source.
std::string NewCellId(Env& env);

// The learned offset (metres, radians; added to every commanded target) and its history.
struct CellOffset {
  double x = 0, y = 0, z = 0, yaw = 0;
  std::int64_t updated_at_ms = 0;  // 0: never learned
  std::int64_t executions = 0;     // executions that stored an offset
};

struct CellRecord {
  std::string id;
  std::string cell_json;  // the full document (api::CellToJson), compact
  std::int64_t created_at_ms = 0;
  CellOffset offset;
  std::string owner;  // the creating API key's id, "" when keys are off (as Job::owner)
};

struct CellPage {
  std::vector<CellRecord> cells;  // newest first
  std::string next_page_token;    // empty on the last page
};

struct ObservationKey {
  std::string execution_id;
  std::int64_t bin = 0, step = 0, attempt = 0;
};

enum class ObservationPosted { kAccepted, kReplayed };  // replayed: the same pose again

// The answer to a POST /v1/executions/{id}/observations kept under its Idempotency-Key.
struct ObservationAnswer {
  std::string body_sha256;  // hex digest of the request body the answer was for
  int status = 0;
  std::string body;  // the answer's JSON
};

inline constexpr std::size_t kMaxCellJsonBytes = 64 * 1024;
inline constexpr std::size_t kMaxObservationBytes = 4 * 1024;
inline constexpr int kMaxCellPage = 100;

class CellStore {
 public:
  explicit CellStore(Env& env) : env_(env) {}
  virtual ~CellStore() = default;
  CellStore(const CellStore&) = delete;
  CellStore& operator=(const CellStore&) = delete;

  // Inserts a cell owned by `owner` with a zero offset, durably before returning.
  Result<CellRecord> Create(const std::string& cell_json, std::int64_t now_ms,
                            const std::string& owner = "");
  Result<CellRecord> Get(const std::string& id);       // kNotFound
  Result<std::string> OwnerOf(const std::string& id);  // kNotFound
  // Newest first; limit 1..kMaxCellPage; a malformed page_token -> kInvalidArgument. `owner`:
  // only that owner's cells (nullopt: everyone's).
  Result<CellPage> List(int limit, const std::string& page_token,
                        const std::optional<std::string>& owner = std::nullopt);
  // Replaces the learned offset (counting one more execution). kNotFound.
  Status SetOffset(const std::string& id, const CellOffset& offset, std::int64_t now_ms);
  // Removes the cell (its document and offset), durably; kNotFound. Whether executions still
  // use it is the caller's question (DELETE /v1/cells/{id}).
  Status Delete(const std::string& id);

  // Marks `key` as awaited (a no-op when it already is, or was answered: a restarted wait).
  Status Await(const ObservationKey& key, std::int64_t now_ms);
  // Fills in an awaited observation: kFailedPrecondition when `key` is not awaited,
  // kAlreadyExists when another pose was received for it; the same pose again is kReplayed.
  Result<ObservationPosted> Post(const ObservationKey& key, const std::string& pose_json,
                                 std::int64_t now_ms);
  // The execution's awaited, unanswered observation (at most one at a time), if any.
  Result<std::optional<ObservationKey>> Pending(const std::string& execution_id);
  // The pose posted for `key` once it is: kDeadlineExceeded at `deadline`, kCancelled as soon
  // as `stop()` (checked at least every `poll`) says true.
  Result<std::string> WaitObservation(const ObservationKey& key,
                                      std::chrono::steady_clock::time_point deadline,
                                      std::chrono::milliseconds poll,
                                      const std::function<bool()>& stop);
  // Forgets an execution's observations and kept answers (its job was deleted).
  Status DeleteObservations(const std::string& execution_id);

  // Idempotency-Key on observations: keeps `answer` under (execution_id, key) unless an answer
  // is kept there already, durably, and returns the one kept (the first one wins a race).
  Result<ObservationAnswer> KeepObservationAnswer(const std::string& execution_id,
                                                  const std::string& key,
                                                  const ObservationAnswer& answer,
                                                  std::int64_t now_ms);
  // The answer kept under (execution_id, key), if any.
  Result<std::optional<ObservationAnswer>> KeptObservationAnswer(const std::string& execution_id,
                                                                 const std::string& key);

 protected:
  Env& env() const { return env_; }

 private:
  virtual Result<CellRecord> DoCreate(const std::string& cell_json, std::int64_t now_ms,
                                      const std::string& owner) = 0;
  virtual Result<CellRecord> DoGet(const std::string& id) = 0;
  virtual Result<std::string> DoOwnerOf(const std::string& id) = 0;
  virtual Result<CellPage> DoList(int limit, const std::optional<std::string>& owner,
                                  std::optional<PageCursor> after) = 0;
  virtual Status DoSetOffset(const std::string& id, const CellOffset& offset,
                             std::int64_t now_ms) = 0;
  virtual Status DoDelete(const std::string& id) = 0;
  virtual Status DoAwait(const ObservationKey& key, std::int64_t now_ms) = 0;
  virtual Result<ObservationPosted> DoPost(const ObservationKey& key, const std::string& pose_json,
                                           std::int64_t now_ms) = 0;
  virtual Result<std::optional<ObservationKey>> DoPending(const std::string& execution_id) = 0;
  // The posted pose, "" while awaited; kNotFound when `key` is not awaited at all.
  virtual Result<std::string> DoReadObservation(const ObservationKey& key) = 0;
  virtual Status DoDeleteObservations(const std::string& execution_id) = 0;
  // Inserts unless (execution_id, key) is taken; true when inserted.
  virtual Result<bool> DoInsertAnswer(const std::string& execution_id, const std::string& key,
                                      const ObservationAnswer& answer, std::int64_t now_ms) = 0;
  virtual Result<std::optional<ObservationAnswer>> DoReadAnswer(const std::string& execution_id,
                                                                const std::string& key) = 0;

  Env& env_;
  // Wakes in-process waiters on every Post.
  std::mutex wait_mu_;
  std::condition_variable posted_;
  std::uint64_t posts_ = 0;  // (wait_mu_)
};

}  // namespace jp::service
