#include "service/store/session_store.h"

namespace jp::service {

const char* SessionStateName(SessionState state) {
  return state == SessionState::kOpen ? "open" : "closed";
}

std::optional<SessionState> ParseSessionState(const std::string& name) {
  if (name == "open") return SessionState::kOpen;
  if (name == "closed") return SessionState::kClosed;
  return std::nullopt;
}

std::string NewSessionId(Env& env) { return "s" + RandomHex(env, 16); }

Result<SessionRecord> SessionStore::Create(const std::string& order_json, std::int64_t now_ms,
                                           std::int64_t max_open, const std::string& owner) {
  if (order_json.empty()) return Status::InvalidArgument("a session needs its order document");
  if (max_open < 0) return Status::InvalidArgument("max_open must be >= 0");
  return DoCreate(order_json, now_ms, max_open, owner);
}

Result<SessionRecord> SessionStore::Get(const std::string& id) { return DoGet(id); }

Result<std::string> SessionStore::OwnerOf(const std::string& id) { return DoOwnerOf(id); }

Status SessionStore::Append(const std::string& id, const SessionEvent& event, bool close) {
  if (event.seq < 1) return Status::InvalidArgument("event seq must be >= 1");
  if (event.type != "place" && event.type != "close_bin") {
    return Status::InvalidArgument("unknown session event type '" + event.type + "'");
  }
  if (event.payload.size() > kMaxSessionEventPayloadBytes) {
    return Status::InvalidArgument("session event payload over " +
                                   std::to_string(kMaxSessionEventPayloadBytes) + " bytes");
  }
  if (event.idempotency_key.size() > kMaxSessionKeyBytes) {
    return Status::InvalidArgument("idempotency key over 255 bytes");
  }
  return DoAppend(id, event, close);
}

Status SessionStore::Close(const std::string& id, std::int64_t now_ms) {
  return DoClose(id, now_ms);
}

Status SessionStore::Delete(const std::string& id) { return DoDelete(id); }

Result<std::int64_t> SessionStore::CountOpen() { return DoCountOpen(); }

}  // namespace jp::service
