#include "service/store/memory_session_store.h"

#include <algorithm>

namespace jp::service {

Result<SessionRecord> MemorySessionStore::DoCreate(const std::string& order_json,
                                                   std::int64_t now_ms, std::int64_t max_open,
                                                   const std::string& owner) {
  std::lock_guard<std::mutex> lock(mu_);
  if (max_open > 0) {
    const auto open = std::count_if(sessions_.begin(), sessions_.end(), [](const auto& kv) {
      return kv.second.state == SessionState::kOpen;
    });
    if (open >= max_open) {
      return Status::ResourceExhausted(std::to_string(max_open) +
                                       " sessions are open, the most the server keeps");
    }
  }
  SessionRecord record;
  record.id = NewSessionId(env());
  record.order_json = order_json;
  record.created_at_ms = record.updated_at_ms = now_ms;
  record.owner = owner;
  sessions_[record.id] = record;
  return record;
}

Result<std::string> MemorySessionStore::DoOwnerOf(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) return Status::NotFound("no session " + id);
  return it->second.owner;
}

Result<SessionRecord> MemorySessionStore::DoGet(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) return Status::NotFound("no session " + id);
  return it->second;
}

Status MemorySessionStore::DoAppend(const std::string& id, const SessionEvent& event, bool close) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) return Status::NotFound("no session " + id);
  SessionRecord& s = it->second;
  if (s.state != SessionState::kOpen) {
    return Status::FailedPrecondition("session " + id + " is closed");
  }
  if (event.seq != s.last_seq() + 1) {
    return Status::AlreadyExists("session " + id + " is at event " + std::to_string(s.last_seq()) +
                                 ", not " + std::to_string(event.seq - 1));
  }
  s.events.push_back(event);
  s.updated_at_ms = event.at_ms;
  if (close) s.state = SessionState::kClosed;
  return Status::Ok();
}

Status MemorySessionStore::DoClose(const std::string& id, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) return Status::NotFound("no session " + id);
  if (it->second.state == SessionState::kOpen) {
    it->second.state = SessionState::kClosed;
    it->second.updated_at_ms = now_ms;
  }
  return Status::Ok();
}

Status MemorySessionStore::DoDelete(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  if (sessions_.erase(id) == 0) return Status::NotFound("no session " + id);
  return Status::Ok();
}

Result<std::int64_t> MemorySessionStore::DoCountOpen() {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<std::int64_t>(
      std::count_if(sessions_.begin(), sessions_.end(),
                    [](const auto& kv) { return kv.second.state == SessionState::kOpen; }));
}

}  // namespace jp::service
