#include "service/store/postgres_session_store.h"

namespace jp::service {

namespace {

// Version 1: sessions and their decision logs (a session's events go with it).
constexpr char kSessionSchemaV1[] = R"sql(
CREATE TABLE sessions (
  seq BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  state TEXT NOT NULL CHECK (state IN ('open', 'closed')),
  order_json TEXT NOT NULL,
  created_at_ms BIGINT NOT NULL,
  updated_at_ms BIGINT NOT NULL,
  last_seq BIGINT NOT NULL DEFAULT 0,
  owner TEXT NOT NULL DEFAULT ''
);
CREATE INDEX sessions_state ON sessions (state);
CREATE TABLE session_events (
  session_seq BIGINT NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  seq BIGINT NOT NULL,
  type TEXT NOT NULL CHECK (type IN ('place', 'close_bin')),
  payload TEXT NOT NULL,
  idempotency_key TEXT NOT NULL DEFAULT '',
  at BIGINT NOT NULL,
  PRIMARY KEY (session_seq, seq)
);
)sql";

}  // namespace

Result<std::unique_ptr<PostgresSessionStore>> PostgresSessionStore::Open(const std::string& url,
                                                                         Env& env,
                                                                         int connections) {
  auto pool = std::make_unique<PgPool>(url, connections);
  if (Status s = PgMigrate(*pool, "sessions", "session", kPostgresSessionSchemaVersion,
                           {kSessionSchemaV1});
      !s.ok()) {
    return s;
  }
  return std::unique_ptr<PostgresSessionStore>(new PostgresSessionStore(env, std::move(pool)));
}

Result<SessionRecord> PostgresSessionStore::DoCreate(const std::string& order_json,
                                                     std::int64_t now_ms, std::int64_t max_open,
                                                     const std::string& owner) {
  SessionRecord record;
  record.owner = owner;
  record.id = NewSessionId(env());
  record.order_json = order_json;
  record.created_at_ms = record.updated_at_ms = now_ms;
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    if (max_open > 0) {
      // Creates with a cap take turns, so two replicas cannot both take the last place.
      Result<PgRows> locked =
          conn.Query("SELECT pg_advisory_xact_lock(hashtext(current_schema() || '.jp_sessions'))");
      if (!locked.ok()) return locked.status();
      Result<PgRows> open = conn.Query("SELECT COUNT(*) FROM sessions WHERE state = 'open'");
      if (!open.ok()) return open.status();
      if (open->Int(0, 0) >= max_open) {
        return Status::ResourceExhausted(std::to_string(max_open) +
                                         " sessions are open, the most the server keeps");
      }
    }
    Result<PgRows> inserted = conn.Query(
        "INSERT INTO sessions (id, state, order_json, created_at_ms, updated_at_ms, owner) "
        "VALUES ($1, 'open', $2, $3, $3, $4)",
        record.id, order_json, now_ms, owner);
    return inserted.ok() ? Status::Ok() : inserted.status();
  });
  if (!s.ok()) return s;
  return record;
}

Result<SessionRecord> PostgresSessionStore::DoGet(const std::string& id) {
  SessionRecord record;
  bool found = false;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    // One statement, one snapshot: the row and its log agree.
    Result<PgRows> rows = conn.Query(
        "SELECT s.state, s.order_json, s.created_at_ms, s.updated_at_ms, e.seq, e.type, "
        "e.payload, e.idempotency_key, e.at, s.owner FROM sessions s "
        "LEFT JOIN session_events e ON e.session_seq = s.seq WHERE s.id = $1 ORDER BY e.seq",
        id);
    if (!rows.ok()) return rows.status();
    found = !rows->empty();
    if (!found) return Status::Ok();
    record = SessionRecord{};
    record.id = id;
    record.state = ParseSessionState(rows->Text(0, 0)).value_or(SessionState::kClosed);
    record.order_json = rows->Text(0, 1);
    record.created_at_ms = rows->Int(0, 2);
    record.updated_at_ms = rows->Int(0, 3);
    record.owner = rows->Text(0, 9);
    for (int r = 0; r < rows->size(); ++r) {
      if (rows->IsNull(r, 4)) continue;  // a session without events
      record.events.push_back(
          {rows->Int(r, 4), rows->Text(r, 5), rows->Text(r, 6), rows->Text(r, 7), rows->Int(r, 8)});
    }
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (!found) return Status::NotFound("no session " + id);
  return record;
}

Result<std::string> PostgresSessionStore::DoOwnerOf(const std::string& id) {
  return PgOwnerOf(*pool_, "sessions", "session", id);
}

Status PostgresSessionStore::DoAppend(const std::string& id, const SessionEvent& event,
                                      bool close) {
  return pool_->Transaction([&](PgConnection& conn) -> Status {
    Result<PgRows> changed = conn.Query(
        "UPDATE sessions SET last_seq = $2, updated_at_ms = $3, "
        "state = CASE WHEN $4::integer = 1 THEN 'closed' ELSE state END "
        "WHERE id = $1 AND state = 'open' AND last_seq = $2 - 1 RETURNING seq",
        id, event.seq, event.at_ms, close);
    if (!changed.ok()) return changed.status();
    if (changed->empty()) {
      Result<PgRows> row = conn.Query("SELECT state, last_seq FROM sessions WHERE id = $1", id);
      if (!row.ok()) return row.status();
      if (row->empty()) return Status::NotFound("no session " + id);
      if (row->Text(0, 0) != "open") {
        return Status::FailedPrecondition("session " + id + " is closed");
      }
      return Status::AlreadyExists("session " + id + " is at event " + row->Text(0, 1) + ", not " +
                                   std::to_string(event.seq - 1));
    }
    Result<PgRows> inserted = conn.Query(
        "INSERT INTO session_events (session_seq, seq, type, payload, idempotency_key, at) "
        "VALUES ($1, $2, $3, $4, $5, $6)",
        changed->Int(0, 0), event.seq, event.type, event.payload, event.idempotency_key,
        event.at_ms);
    return inserted.ok() ? Status::Ok() : inserted.status();
  });
}

Status PostgresSessionStore::DoClose(const std::string& id, std::int64_t now_ms) {
  return pool_->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> row = conn.Query(
        "WITH closed AS (UPDATE sessions SET state = 'closed', updated_at_ms = $2 "
        "WHERE id = $1 AND state = 'open' RETURNING 1) "
        "SELECT (SELECT COUNT(*) FROM closed) + (SELECT COUNT(*) FROM sessions WHERE id = $1)",
        id, now_ms);
    if (!row.ok()) return row.status();
    return row->Int(0, 0) > 0 ? Status::Ok() : Status::NotFound("no session " + id);
  });
}

Status PostgresSessionStore::DoDelete(const std::string& id) {
  return pool_->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> deleted = conn.Query("DELETE FROM sessions WHERE id = $1", id);
    if (!deleted.ok()) return deleted.status();
    return deleted->affected() == 1 ? Status::Ok() : Status::NotFound("no session " + id);
  });
}

Result<std::int64_t> PostgresSessionStore::DoCountOpen() {
  std::int64_t open = 0;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> rows = conn.Query("SELECT COUNT(*) FROM sessions WHERE state = 'open'");
    if (!rows.ok()) return rows.status();
    open = rows->Int(0, 0);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return open;
}

}  // namespace jp::service
