#include "service/store/sqlite_cell_store.h"

#include <climits>

#include "service/store/sqlite_job_rows.h"
#include "service/store/sqlite_job_schema.h"

namespace jp::service {

using sqlite_rows::Execute;

namespace {

// Version 1: cells with their learned offset, and live cells' observations (pose_json '' while
// the worker waits for it).
constexpr char kCellSchemaV1[] = R"sql(
CREATE TABLE cells (
  seq INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  cell_json TEXT NOT NULL,
  created_at_ms INTEGER NOT NULL,
  offset_x REAL NOT NULL DEFAULT 0,
  offset_y REAL NOT NULL DEFAULT 0,
  offset_z REAL NOT NULL DEFAULT 0,
  offset_yaw REAL NOT NULL DEFAULT 0,
  offset_updated_at_ms INTEGER NOT NULL DEFAULT 0,
  executions INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX cells_created ON cells (created_at_ms, seq);
CREATE TABLE observations (
  execution_id TEXT NOT NULL,
  bin INTEGER NOT NULL,
  step INTEGER NOT NULL,
  attempt INTEGER NOT NULL,
  pose_json TEXT NOT NULL DEFAULT '',
  awaited_at_ms INTEGER NOT NULL,
  received_at_ms INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY (execution_id, bin, step, attempt)
) WITHOUT ROWID;
INSERT INTO schema_versions (component, version) VALUES ('cells', 1)
  ON CONFLICT (component) DO UPDATE SET version = 1;
)sql";

// Version 2: owners (the creating API key's id; '' before keys), as jobs have, and the index
// a tenant's listing walks in keyset order.
constexpr char kCellSchemaV2[] = R"sql(
ALTER TABLE cells ADD COLUMN owner TEXT NOT NULL DEFAULT '';
CREATE INDEX cells_owner_created ON cells (owner, created_at_ms, seq);
UPDATE schema_versions SET version = 2 WHERE component = 'cells';
)sql";

// Version 3: answers to observations kept under their Idempotency-Key, per execution.
constexpr char kCellSchemaV3[] = R"sql(
CREATE TABLE observation_answers (
  execution_id TEXT NOT NULL,
  idempotency_key TEXT NOT NULL,
  body_sha256 TEXT NOT NULL,
  status INTEGER NOT NULL,
  answer TEXT NOT NULL,
  created_at_ms INTEGER NOT NULL,
  PRIMARY KEY (execution_id, idempotency_key)
) WITHOUT ROWID;
UPDATE schema_versions SET version = 3 WHERE component = 'cells';
)sql";

constexpr char kCellColumns[] =
    "id, cell_json, created_at_ms, offset_x, offset_y, offset_z, offset_yaw, "
    "offset_updated_at_ms, executions, seq, owner";

// A row of kCellColumns.
CellRecord RowToCell(const ScopedStatement& st) {
  CellRecord r;
  r.id = st.Text(0);
  r.cell_json = st.Text(1);
  r.created_at_ms = st.Int(2);
  r.offset = {st.Double(3), st.Double(4), st.Double(5), st.Double(6), st.Int(7), st.Int(8)};
  r.owner = st.Text(10);
  return r;
}

void BindKey(ScopedStatement& st, const ObservationKey& key) {
  st.Bind(1, key.execution_id).Bind(2, key.bin).Bind(3, key.step).Bind(4, key.attempt);
}

}  // namespace

Status MigrateCellSchema(SqliteConnection& conn) {
  return sqlite_rows::MigrateComponent(conn, "cells", "cell", kCellSchemaVersion,
                                       {kCellSchemaV1, kCellSchemaV2, kCellSchemaV3});
}

Result<std::unique_ptr<SqliteCellStore>> SqliteCellStore::Open(const std::string& path, Env& env) {
  Result<std::unique_ptr<SqliteConnection>> conn = SqliteConnection::Open(path);
  if (!conn.ok()) return conn.status();
  Status s = ConfigureJobConnection(**conn);
  if (s.ok()) s = MigrateCellSchema(**conn);
  if (!s.ok()) return s;
  return std::unique_ptr<SqliteCellStore>(new SqliteCellStore(env, std::move(*conn)));
}

Result<std::vector<CellRecord>> SqliteCellStore::Query(
    const std::string& tail, const std::function<void(ScopedStatement&)>& bind) {
  Result<sqlite3_stmt*> stmt =
      conn_->Prepare(std::string("SELECT ") + kCellColumns + " FROM cells " + tail);
  if (!stmt.ok()) return stmt.status();
  ScopedStatement st(*stmt);
  bind(st);
  std::vector<CellRecord> out;
  for (;;) {
    int rc = st.Step();
    if (rc == SQLITE_DONE) return out;
    if (rc != SQLITE_ROW) return SqliteError(conn_->db(), rc, "read cells");
    out.push_back(RowToCell(st));
  }
}

Result<CellRecord> SqliteCellStore::DoCreate(const std::string& cell_json, std::int64_t now_ms,
                                             const std::string& owner) {
  std::lock_guard<std::mutex> lock(mu_);
  CellRecord record;
  record.id = NewCellId(env());
  record.cell_json = cell_json;
  record.created_at_ms = now_ms;
  record.owner = owner;
  Result<std::int64_t> inserted = Execute(
      *conn_, "INSERT INTO cells (id, cell_json, created_at_ms, owner) VALUES (?1, ?2, ?3, ?4)",
      [&](ScopedStatement& st) {
        st.Bind(1, record.id).Bind(2, cell_json).Bind(3, now_ms).Bind(4, owner);
      });
  if (!inserted.ok()) return inserted.status();
  return record;
}

Result<CellRecord> SqliteCellStore::DoGet(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::vector<CellRecord>> rows =
      Query("WHERE id = ?1", [&](ScopedStatement& st) { st.Bind(1, id); });
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return Status::NotFound("no cell " + id);
  return std::move(rows->front());
}

Result<std::string> SqliteCellStore::DoOwnerOf(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::optional<std::string>> owner =
      sqlite_rows::QueryOptionalText(*conn_, "SELECT owner FROM cells WHERE id = ?1",
                                     [&](ScopedStatement& st) { st.Bind(1, id); });
  if (!owner.ok()) return owner.status();
  if (!owner->has_value()) return Status::NotFound("no cell " + id);
  return std::move(**owner);
}

Result<CellPage> SqliteCellStore::DoList(int limit, const std::optional<std::string>& owner,
                                         std::optional<PageCursor> after) {
  std::lock_guard<std::mutex> lock(mu_);
  const PageCursor from = after.value_or(PageCursor{INT64_MAX, INT64_MAX});
  // One more than asked tells whether another page follows. An owner's listing walks
  // cells_owner_created.
  Result<sqlite3_stmt*> stmt = conn_->Prepare(
      std::string("SELECT ") + kCellColumns + " FROM cells WHERE (created_at_ms, seq) < (?1, ?2)" +
      (owner ? " AND owner = ?4" : "") + " ORDER BY created_at_ms DESC, seq DESC LIMIT ?3");
  if (!stmt.ok()) return stmt.status();
  ScopedStatement st(*stmt);
  st.Bind(1, from.created_at_ms).Bind(2, from.seq).Bind(3, static_cast<std::int64_t>(limit + 1));
  if (owner) st.Bind(4, *owner);
  CellPage page;
  PageCursor last;
  for (;;) {
    int rc = st.Step();
    if (rc == SQLITE_DONE) break;
    if (rc != SQLITE_ROW) return SqliteError(conn_->db(), rc, "list cells");
    if (static_cast<int>(page.cells.size()) == limit) {
      page.next_page_token = EncodePageToken(last);
      break;
    }
    page.cells.push_back(RowToCell(st));
    last = {page.cells.back().created_at_ms, st.Int(9)};
  }
  return page;
}

Status SqliteCellStore::DoSetOffset(const std::string& id, const CellOffset& o,
                                    std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::int64_t> changed = Execute(
      *conn_,
      "UPDATE cells SET offset_x = ?2, offset_y = ?3, offset_z = ?4, offset_yaw = ?5, "
      "offset_updated_at_ms = ?6, executions = executions + 1 WHERE id = ?1",
      [&](ScopedStatement& st) {
        st.Bind(1, id).Bind(2, o.x).Bind(3, o.y).Bind(4, o.z).Bind(5, o.yaw).Bind(6, now_ms);
      });
  if (!changed.ok()) return changed.status();
  return *changed == 1 ? Status::Ok() : Status::NotFound("no cell " + id);
}

Status SqliteCellStore::DoDelete(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::int64_t> changed = Execute(*conn_, "DELETE FROM cells WHERE id = ?1",
                                         [&](ScopedStatement& st) { st.Bind(1, id); });
  if (!changed.ok()) return changed.status();
  return *changed == 1 ? Status::Ok() : Status::NotFound("no cell " + id);
}

Status SqliteCellStore::DoAwait(const ObservationKey& key, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::int64_t> inserted =
      Execute(*conn_,
              "INSERT INTO observations (execution_id, bin, step, attempt, awaited_at_ms) "
              "VALUES (?1, ?2, ?3, ?4, ?5) ON CONFLICT DO NOTHING",
              [&](ScopedStatement& st) {
                BindKey(st, key);
                st.Bind(5, now_ms);
              });
  return inserted.ok() ? Status::Ok() : inserted.status();
}

Result<ObservationPosted> SqliteCellStore::DoPost(const ObservationKey& key,
                                                  const std::string& pose_json,
                                                  std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::int64_t> changed = Execute(*conn_,
                                         "UPDATE observations SET pose_json = ?5, "
                                         "received_at_ms = ?6 WHERE execution_id = ?1 AND "
                                         "bin = ?2 AND step = ?3 AND attempt = ?4 AND "
                                         "pose_json = ''",
                                         [&](ScopedStatement& st) {
                                           BindKey(st, key);
                                           st.Bind(5, pose_json).Bind(6, now_ms);
                                         });
  if (!changed.ok()) return changed.status();
  if (*changed == 1) return ObservationPosted::kAccepted;
  Result<sqlite3_stmt*> stmt = conn_->Prepare(
      "SELECT pose_json FROM observations WHERE execution_id = ?1 AND bin = ?2 AND step = ?3 "
      "AND attempt = ?4");
  if (!stmt.ok()) return stmt.status();
  ScopedStatement st(*stmt);
  BindKey(st, key);
  int rc = st.Step();
  if (rc == SQLITE_DONE) return Status::FailedPrecondition("this observation is not awaited");
  if (rc != SQLITE_ROW) return SqliteError(conn_->db(), rc, "read observation");
  if (st.Text(0) == pose_json) return ObservationPosted::kReplayed;
  return Status::AlreadyExists("another pose was received for this observation");
}

Result<std::optional<ObservationKey>> SqliteCellStore::DoPending(const std::string& execution_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<sqlite3_stmt*> stmt = conn_->Prepare(
      "SELECT bin, step, attempt FROM observations WHERE execution_id = ?1 AND pose_json = '' "
      "ORDER BY bin, step, attempt LIMIT 1");
  if (!stmt.ok()) return stmt.status();
  ScopedStatement st(*stmt);
  st.Bind(1, execution_id);
  int rc = st.Step();
  if (rc == SQLITE_DONE) return std::optional<ObservationKey>();
  if (rc != SQLITE_ROW) return SqliteError(conn_->db(), rc, "read observations");
  return std::optional<ObservationKey>(
      ObservationKey{execution_id, st.Int(0), st.Int(1), st.Int(2)});
}

Result<std::string> SqliteCellStore::DoReadObservation(const ObservationKey& key) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<sqlite3_stmt*> stmt = conn_->Prepare(
      "SELECT pose_json FROM observations WHERE execution_id = ?1 AND bin = ?2 AND step = ?3 "
      "AND attempt = ?4");
  if (!stmt.ok()) return stmt.status();
  ScopedStatement st(*stmt);
  BindKey(st, key);
  int rc = st.Step();
  if (rc == SQLITE_DONE) return Status::NotFound("this observation is not awaited");
  if (rc != SQLITE_ROW) return SqliteError(conn_->db(), rc, "read observation");
  return st.Text(0);
}

Status SqliteCellStore::DoDeleteObservations(const std::string& execution_id) {
  std::lock_guard<std::mutex> lock(mu_);
  for (const char* sql : {"DELETE FROM observations WHERE execution_id = ?1",
                          "DELETE FROM observation_answers WHERE execution_id = ?1"}) {
    Result<std::int64_t> deleted =
        Execute(*conn_, sql, [&](ScopedStatement& st) { st.Bind(1, execution_id); });
    if (!deleted.ok()) return deleted.status();
  }
  return Status::Ok();
}

Result<bool> SqliteCellStore::DoInsertAnswer(const std::string& execution_id,
                                             const std::string& key,
                                             const ObservationAnswer& answer, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::int64_t> inserted = Execute(
      *conn_,
      "INSERT INTO observation_answers (execution_id, idempotency_key, body_sha256, status, "
      "answer, created_at_ms) VALUES (?1, ?2, ?3, ?4, ?5, ?6) ON CONFLICT DO NOTHING",
      [&](ScopedStatement& st) {
        st.Bind(1, execution_id)
            .Bind(2, key)
            .Bind(3, answer.body_sha256)
            .Bind(4, static_cast<std::int64_t>(answer.status))
            .Bind(5, answer.body)
            .Bind(6, now_ms);
      });
  if (!inserted.ok()) return inserted.status();
  return *inserted == 1;
}

Result<std::optional<ObservationAnswer>> SqliteCellStore::DoReadAnswer(
    const std::string& execution_id, const std::string& key) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<sqlite3_stmt*> stmt = conn_->Prepare(
      "SELECT body_sha256, status, answer FROM observation_answers WHERE execution_id = ?1 AND "
      "idempotency_key = ?2");
  if (!stmt.ok()) return stmt.status();
  ScopedStatement st(*stmt);
  st.Bind(1, execution_id).Bind(2, key);
  int rc = st.Step();
  if (rc == SQLITE_DONE) return std::optional<ObservationAnswer>();
  if (rc != SQLITE_ROW) return SqliteError(conn_->db(), rc, "read observation answer");
  return std::optional<ObservationAnswer>(
      ObservationAnswer{st.Text(0), static_cast<int>(st.Int(1)), st.Text(2)});
}

}  // namespace jp::service
