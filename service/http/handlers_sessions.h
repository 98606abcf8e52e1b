// The session API of a live packing cell (issue 10): POST /v1/sessions opens a session on an
// order's bin and catalogue; each POST .../arrivals asks the quasi-online planner where the
// arriving unit goes and commits it; POST .../bins/close closes the open bin; GET shows the plan
// so far; DELETE forgets the session. Every committed decision is in the SessionStore before the
// answer leaves; a session is rebuilt after a restart by replaying them (Commit, never a new
// decision). Handlers run on the store pool, never on an I/O thread; the arrivals to one session
// are serialised by its mutex.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "service/http/handlers_context.h"
#include "service/store/session_store.h"

namespace jp::service {

// Documented bounds (README "Limits", openapi.yaml); the others are ServerConfig's
// max_sessions, max_session_units and max_session_item_types.
inline constexpr std::size_t kMaxSessionBodyBytes = 1 << 20;  // POST /v1/sessions
inline constexpr std::size_t kMaxArrivalBodyBytes = 16 * 1024;

struct LiveSession;

// The planners of the open sessions this process has touched, by id; a miss rebuilds from the
// store. Closed and deleted sessions leave it, so it holds at most max_open entries.
class LiveSessions {
 public:
  std::shared_ptr<LiveSession> Find(const std::string& id);
  // Keeps `live` unless the id already has one; returns the one kept.
  std::shared_ptr<LiveSession> Adopt(const std::string& id, std::shared_ptr<LiveSession> live);
  void Drop(const std::string& id);

 private:
  std::mutex mu_;
  std::unordered_map<std::string, std::shared_ptr<LiveSession>> by_id_;
};

HttpResponse HandleCreateSession(const HandlerContext& ctx, const HttpRequest& request);
HttpResponse HandleGetSession(const HandlerContext& ctx, const std::string& id);
HttpResponse HandleDeleteSession(const HandlerContext& ctx, const std::string& id);
HttpResponse HandleSessionArrival(const HandlerContext& ctx, const HttpRequest& request,
                                  const std::string& id);
HttpResponse HandleCloseSessionBin(const HandlerContext& ctx, const HttpRequest& request,
                                   const std::string& id);

}  // namespace jp::service
