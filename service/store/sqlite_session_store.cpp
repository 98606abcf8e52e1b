#include "service/store/sqlite_session_store.h"

#include "service/store/sqlite_job_rows.h"
#include "service/store/sqlite_job_schema.h"

namespace jp::service {

using sqlite_rows::Execute;
using sqlite_rows::kNoBind;
using sqlite_rows::QueryInt;

namespace {

// Version 1: sessions and their decision logs. session_events.session_seq is the session's row
// key (sessions.seq), growing with time, as job_events does for jobs.
constexpr char kSessionSchemaV1[] = R"sql(
CREATE TABLE sessions (
  seq INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  state TEXT NOT NULL CHECK (state IN ('open', 'closed')),
  order_json TEXT NOT NULL,
  created_at_ms INTEGER NOT NULL,
  updated_at_ms INTEGER NOT NULL,
  last_seq INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX sessions_state ON sessions (state);
CREATE TABLE session_events (
  session_seq INTEGER NOT NULL,
  seq INTEGER NOT NULL,
  type TEXT NOT NULL CHECK (type IN ('place', 'close_bin')),
  payload TEXT NOT NULL,
  idempotency_key TEXT NOT NULL DEFAULT '',
  at INTEGER NOT NULL,
  PRIMARY KEY (session_seq, seq)
) WITHOUT ROWID;
INSERT INTO schema_versions (component, version) VALUES ('sessions', 1)
  ON CONFLICT (component) DO UPDATE SET version = 1;
)sql";

// Version 2: owners (the creating API key's id; '' before keys), as jobs have.
constexpr char kSessionSchemaV2[] = R"sql(
ALTER TABLE sessions ADD COLUMN owner TEXT NOT NULL DEFAULT '';
UPDATE schema_versions SET version = 2 WHERE component = 'sessions';
)sql";

}  // namespace

Status MigrateSessionSchema(SqliteConnection& conn) {
  return sqlite_rows::MigrateComponent(conn, "sessions", "session", kSessionSchemaVersion,
                                       {kSessionSchemaV1, kSessionSchemaV2});
}

Result<std::unique_ptr<SqliteSessionStore>> SqliteSessionStore::Open(const std::string& path,
                                                                     Env& env) {
  Result<std::unique_ptr<SqliteConnection>> conn = SqliteConnection::Open(path);
  if (!conn.ok()) return conn.status();
  Status s = ConfigureJobConnection(**conn);
  if (s.ok()) s = MigrateSessionSchema(**conn);
  if (!s.ok()) return s;
  return std::unique_ptr<SqliteSessionStore>(new SqliteSessionStore(env, std::move(*conn)));
}

template <typename F>
Status SqliteSessionStore::InTransaction(F&& body) {
  Status s = conn_->Exec("BEGIN IMMEDIATE");
  if (!s.ok()) return s;
  s = body();
  if (s.ok()) s = conn_->Exec("COMMIT");
  if (!s.ok() && !sqlite3_get_autocommit(conn_->db())) (void)conn_->Exec("ROLLBACK");
  return s;
}

Result<SessionRecord> SqliteSessionStore::DoCreate(const std::string& order_json,
                                                   std::int64_t now_ms, std::int64_t max_open,
                                                   const std::string& owner) {
  std::lock_guard<std::mutex> lock(mu_);
  SessionRecord record;
  record.id = NewSessionId(env());
  record.order_json = order_json;
  record.created_at_ms = record.updated_at_ms = now_ms;
  record.owner = owner;
  Status s = InTransaction([&]() -> Status {
    if (max_open > 0) {
      Result<std::int64_t> open =
          QueryInt(*conn_, "SELECT COUNT(*) FROM sessions WHERE state = 'open'", kNoBind);
      if (!open.ok()) return open.status();
      if (*open >= max_open) {
        return Status::ResourceExhausted(std::to_string(max_open) +
                                         " sessions are open, the most the server keeps");
      }
    }
    Result<std::int64_t> inserted =
        Execute(*conn_,
                "INSERT INTO sessions (id, state, order_json, created_at_ms, updated_at_ms, owner) "
                "VALUES (?1, 'open', ?2, ?3, ?3, ?4)",
                [&](ScopedStatement& st) {
                  st.Bind(1, record.id).Bind(2, order_json).Bind(3, now_ms).Bind(4, owner);
                });
    return inserted.ok() ? Status::Ok() : inserted.status();
  });
  if (!s.ok()) return s;
  return record;
}

Result<SessionRecord> SqliteSessionStore::DoGet(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  // One read transaction: the row and its log agree.
  if (Status s = conn_->Exec("BEGIN"); !s.ok()) return s;
  SessionRecord record;
  Status status = Status::Ok();
  std::int64_t row_seq = 0;
  {
    Result<sqlite3_stmt*> stmt = conn_->Prepare(
        "SELECT seq, state, order_json, created_at_ms, updated_at_ms, owner FROM sessions "
        "WHERE id = ?1");
    if (!stmt.ok()) {
      status = stmt.status();
    } else {
      ScopedStatement st(*stmt);
      st.Bind(1, id);
      int rc = st.Step();
      if (rc == SQLITE_ROW) {
        row_seq = st.Int(0);
        record.id = id;
        record.state = ParseSessionState(st.Text(1)).value_or(SessionState::kClosed);
        record.order_json = st.Text(2);
        record.created_at_ms = st.Int(3);
        record.updated_at_ms = st.Int(4);
        record.owner = st.Text(5);
      } else if (rc == SQLITE_DONE) {
        status = Status::NotFound("no session " + id);
      } else {
        status = SqliteError(conn_->db(), rc, "read session");
      }
    }
  }
  if (status.ok()) {
    Result<sqlite3_stmt*> stmt = conn_->Prepare(
        "SELECT seq, type, payload, idempotency_key, at FROM session_events "
        "WHERE session_seq = ?1 ORDER BY seq");
    if (!stmt.ok()) {
      status = stmt.status();
    } else {
      ScopedStatement st(*stmt);
      st.Bind(1, row_seq);
      for (;;) {
        int rc = st.Step();
        if (rc == SQLITE_DONE) break;
        if (rc != SQLITE_ROW) {
          status = SqliteError(conn_->db(), rc, "read session events");
          break;
        }
        record.events.push_back({st.Int(0), st.Text(1), st.Text(2), st.Text(3), st.Int(4)});
      }
    }
  }
  (void)conn_->Exec("COMMIT");
  if (!status.ok()) return status;
  return record;
}

Result<std::string> SqliteSessionStore::DoOwnerOf(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::optional<std::string>> owner =
      sqlite_rows::QueryOptionalText(*conn_, "SELECT owner FROM sessions WHERE id = ?1",
                                     [&](ScopedStatement& st) { st.Bind(1, id); });
  if (!owner.ok()) return owner.status();
  if (!owner->has_value()) return Status::NotFound("no session " + id);
  return std::move(**owner);
}

Status SqliteSessionStore::DoAppend(const std::string& id, const SessionEvent& event, bool close) {
  std::lock_guard<std::mutex> lock(mu_);
  return InTransaction([&]() -> Status {
    Result<std::int64_t> changed = Execute(*conn_,
                                           "UPDATE sessions SET last_seq = ?2, updated_at_ms = ?3, "
                                           "state = CASE WHEN ?4 THEN 'closed' ELSE state END "
                                           "WHERE id = ?1 AND state = 'open' AND last_seq = ?2 - 1",
                                           [&](ScopedStatement& st) {
                                             st.Bind(1, id).Bind(2, event.seq).Bind(3, event.at_ms);
                                             st.Bind(4, std::int64_t{close ? 1 : 0});
                                           });
    if (!changed.ok()) return changed.status();
    if (*changed != 1) {
      Result<sqlite3_stmt*> stmt =
          conn_->Prepare("SELECT state, last_seq FROM sessions WHERE id = ?1");
      if (!stmt.ok()) return stmt.status();
      ScopedStatement st(*stmt);
      st.Bind(1, id);
      int rc = st.Step();
      if (rc == SQLITE_DONE) return Status::NotFound("no session " + id);
      if (rc != SQLITE_ROW) return SqliteError(conn_->db(), rc, "read session");
      if (st.Text(0) != "open") return Status::FailedPrecondition("session " + id + " is closed");
      return Status::AlreadyExists("session " + id + " is at event " + std::to_string(st.Int(1)) +
                                   ", not " + std::to_string(event.seq - 1));
    }
    Result<std::int64_t> inserted =
        Execute(*conn_,
                "INSERT INTO session_events (session_seq, seq, type, payload, idempotency_key, at) "
                "SELECT seq, ?2, ?3, ?4, ?5, ?6 FROM sessions WHERE id = ?1",
                [&](ScopedStatement& st) {
                  st.Bind(1, id).Bind(2, event.seq).Bind(3, event.type).Bind(4, event.payload);
                  st.Bind(5, event.idempotency_key).Bind(6, event.at_ms);
                });
    return inserted.ok() ? Status::Ok() : inserted.status();
  });
}

Status SqliteSessionStore::DoClose(const std::string& id, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  return InTransaction([&]() -> Status {
    Result<std::int64_t> exists = QueryInt(*conn_, "SELECT COUNT(*) FROM sessions WHERE id = ?1",
                                           [&](ScopedStatement& st) { st.Bind(1, id); });
    if (!exists.ok()) return exists.status();
    if (*exists == 0) return Status::NotFound("no session " + id);
    Result<std::int64_t> changed =
        Execute(*conn_,
                "UPDATE sessions SET state = 'closed', updated_at_ms = ?2 "
                "WHERE id = ?1 AND state = 'open'",
                [&](ScopedStatement& st) { st.Bind(1, id).Bind(2, now_ms); });
    return changed.ok() ? Status::Ok() : changed.status();
  });
}

Status SqliteSessionStore::DoDelete(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  return InTransaction([&]() -> Status {
    Result<std::int64_t> events = Execute(
        *conn_,
        "DELETE FROM session_events WHERE session_seq = (SELECT seq FROM sessions WHERE id = ?1)",
        [&](ScopedStatement& st) { st.Bind(1, id); });
    if (!events.ok()) return events.status();
    Result<std::int64_t> changed = Execute(*conn_, "DELETE FROM sessions WHERE id = ?1",
                                           [&](ScopedStatement& st) { st.Bind(1, id); });
    if (!changed.ok()) return changed.status();
    return *changed == 1 ? Status::Ok() : Status::NotFound("no session " + id);
  });
}

Result<std::int64_t> SqliteSessionStore::DoCountOpen() {
  std::lock_guard<std::mutex> lock(mu_);
  return QueryInt(*conn_, "SELECT COUNT(*) FROM sessions WHERE state = 'open'", kNoBind);
}

}  // namespace jp::service
