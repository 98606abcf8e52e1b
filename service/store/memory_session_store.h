// The in-memory SessionStore: SqliteSessionStore's twin with identical semantics, for tests and
// `--store memory`. Nothing survives the process.
#pragma once

#include <map>
#include <mutex>
#include <string>

#include "service/store/session_store.h"

namespace jp::service {

class MemorySessionStore final : public SessionStore {
 public:
  explicit MemorySessionStore(Env& env = RealEnv()) : SessionStore(env) {}

 private:
  Result<SessionRecord> DoCreate(const std::string& order_json, std::int64_t now_ms,
                                 std::int64_t max_open, const std::string& owner) override;
  Result<SessionRecord> DoGet(const std::string& id) override;
  Result<std::string> DoOwnerOf(const std::string& id) override;
  Status DoAppend(const std::string& id, const SessionEvent& event, bool close) override;
  Status DoClose(const std::string& id, std::int64_t now_ms) override;
  Status DoDelete(const std::string& id) override;
  Result<std::int64_t> DoCountOpen() override;

  std::mutex mu_;
  std::map<std::string, SessionRecord> sessions_;
};

}  // namespace jp::service
