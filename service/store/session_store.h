// The one interface behind which live-cell sessions are kept (POST /v1/sessions): the session's
// order document and its append-only log of committed decisions. The store never interprets
// either: the HTTP layer writes the order as it parsed it and each event's payload as JSON, and
// rebuilds a session after a restart by replaying the log (placements with Commit, never
// re-deciding). Implementations: SqliteSessionStore (durable, beside the jobs in the same
// database file) and MemorySessionStore (the in-memory twin for tests). Thread-safe.
//
// Non-virtual interface, as JobStore: the public methods validate, the Do* hooks store.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/model/status.h"
#include "service/common/env.h"

namespace jp::service {

enum class SessionState { kOpen, kClosed };
const char* SessionStateName(SessionState state);  // "open", "closed"
std::optional<SessionState> ParseSessionState(const std::string& name);

// Session ids: "s" + 32 hex digits from the Env's secure random source (a bearer capability,
// like a job id).
std::string NewSessionId(Env& env);

struct SessionEvent {
  std::int64_t seq = 0;         // 1, 2, ... in the session's log
  std::string type;             // "place" or "close_bin" (the HTTP layer's vocabulary)
  std::string payload;          // JSON text, opaque here
  std::string idempotency_key;  // "" when the request had none
  std::int64_t at_ms = 0;
};

struct SessionRecord {
  std::string id;
  SessionState state = SessionState::kOpen;
  std::string order_json;
  std::int64_t created_at_ms = 0;
  std::int64_t updated_at_ms = 0;
  std::vector<SessionEvent> events;  // in seq order; Get returns all of them
  std::string owner;  // the creating API key's id, "" when keys are off (as Job::owner)
  std::int64_t last_seq() const { return events.empty() ? 0 : events.back().seq; }
};

// Bounds the store enforces for every implementation.
inline constexpr std::size_t kMaxSessionEventPayloadBytes = 16 * 1024;
inline constexpr std::size_t kMaxSessionKeyBytes = 255;

class SessionStore {
 public:
  explicit SessionStore(Env& env) : env_(env) {}
  virtual ~SessionStore() = default;
  SessionStore(const SessionStore&) = delete;
  SessionStore& operator=(const SessionStore&) = delete;

  // Inserts an open session owned by `owner`, durably before returning. kResourceExhausted
  // when `max_open` sessions (everyone's) are already open (0 = no limit).
  Result<SessionRecord> Create(const std::string& order_json, std::int64_t now_ms,
                               std::int64_t max_open, const std::string& owner = "");
  Result<SessionRecord> Get(const std::string& id);
  // The owner of session `id` (kNotFound), without reading its log.
  Result<std::string> OwnerOf(const std::string& id);
  // Appends `event` (its seq must be the session's last_seq() + 1: a writer that lost a race
  // gets kAlreadyExists and changes nothing) to an open session, durably; `close` also closes the
  // session in the same transaction. kNotFound; kFailedPrecondition when it is closed.
  Status Append(const std::string& id, const SessionEvent& event, bool close);
  // Closes an open session (closing a closed one is a no-op). kNotFound.
  Status Close(const std::string& id, std::int64_t now_ms);
  // Removes the session and its log, open or closed. kNotFound.
  Status Delete(const std::string& id);
  Result<std::int64_t> CountOpen();

 protected:
  Env& env() const { return env_; }

 private:
  virtual Result<SessionRecord> DoCreate(const std::string& order_json, std::int64_t now_ms,
                                         std::int64_t max_open, const std::string& owner) = 0;
  virtual Result<SessionRecord> DoGet(const std::string& id) = 0;
  virtual Result<std::string> DoOwnerOf(const std::string& id) = 0;
  virtual Status DoAppend(const std::string& id, const SessionEvent& event, bool close) = 0;
  virtual Status DoClose(const std::string& id, std::int64_t now_ms) = 0;
  virtual Status DoDelete(const std::string& id) = 0;
  virtual Result<std::int64_t> DoCountOpen() = 0;

  Env& env_;
};

}  // namespace jp::service
