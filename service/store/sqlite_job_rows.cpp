#include "service/store/sqlite_job_rows.h"

namespace jp::service::sqlite_rows {

const char kColumns[] =
    "id, status, order_json, idempotency_key, body_sha256, result_json, error, placed, total, "
    "created_at_ms, started_at_ms, finished_at_ms, attempts, cancel_requested, lease_owner, "
    "lease_expires_ms, version, kind, order_id, planner, units, event_seq, owner, seq";
const Binder kNoBind = [](ScopedStatement&) {};

namespace {

constexpr int kSeqColumn = 23;

Job RowToJob(const ScopedStatement& s) {
  Job j;
  j.id = s.Text(0);
  j.status = ParseJobStatus(s.Text(1)).value_or(JobStatus::kFailed);  // CHECK keeps it valid
  j.order_json = s.Text(2);
  j.idempotency_key = s.Text(3);
  j.body_sha256 = s.Text(4);
  j.result_json = s.Text(5);
  j.error = s.Text(6);
  j.placed = s.Int(7);
  j.total = s.Int(8);
  j.created_at_ms = s.Int(9);
  j.started_at_ms = s.Int(10);
  j.finished_at_ms = s.Int(11);
  j.attempts = static_cast<int>(s.Int(12));
  j.cancel_requested = s.Int(13) != 0;
  j.lease_owner = s.Text(14);
  j.lease_expires_ms = s.Int(15);
  j.version = s.Int(16);
  j.kind = ParseJobKind(s.Text(17)).value_or(JobKind::kPack);  // CHECK keeps it valid
  j.order_id = s.Text(18);
  j.planner = s.Text(19);
  j.units = s.Int(20);
  j.event_seq = s.Int(21);
  j.owner = s.Text(22);
  return j;
}

}  // namespace

Result<std::vector<Row>> QueryJobs(SqliteConnection& conn, const std::string& sql,
                                   const Binder& bind) {
  Result<sqlite3_stmt*> stmt = conn.Prepare(sql);
  if (!stmt.ok()) return stmt.status();
  ScopedStatement s(*stmt);
  bind(s);
  std::vector<Row> rows;
  for (;;) {
    int rc = s.Step();
    if (rc == SQLITE_DONE) return rows;
    if (rc != SQLITE_ROW) return SqliteError(conn.db(), rc, "query jobs");
    rows.push_back({RowToJob(s), s.Int(kSeqColumn)});
  }
}

Result<std::int64_t> Execute(SqliteConnection& conn, const std::string& sql, const Binder& bind) {
  Result<sqlite3_stmt*> stmt = conn.Prepare(sql);
  if (!stmt.ok()) return stmt.status();
  ScopedStatement s(*stmt);
  bind(s);
  int rc = s.Step();
  while (rc == SQLITE_ROW) rc = s.Step();
  if (rc != SQLITE_DONE) return SqliteError(conn.db(), rc, "execute");
  return static_cast<std::int64_t>(sqlite3_changes64(conn.db()));
}

Result<std::int64_t> QueryInt(SqliteConnection& conn, const std::string& sql, const Binder& bind) {
  Result<sqlite3_stmt*> stmt = conn.Prepare(sql);
  if (!stmt.ok()) return stmt.status();
  ScopedStatement s(*stmt);
  bind(s);
  int rc = s.Step();
  if (rc != SQLITE_ROW) return SqliteError(conn.db(), rc, "query");
  return s.Int(0);
}

Result<std::optional<std::string>> QueryOptionalText(SqliteConnection& conn, const std::string& sql,
                                                     const Binder& bind) {
  Result<sqlite3_stmt*> stmt = conn.Prepare(sql);
  if (!stmt.ok()) return stmt.status();
  ScopedStatement s(*stmt);
  bind(s);
  int rc = s.Step();
  if (rc == SQLITE_DONE) return std::optional<std::string>();
  if (rc != SQLITE_ROW) return SqliteError(conn.db(), rc, "query");
  return std::optional<std::string>(s.Text(0));
}

std::string Sql(const std::string& head, const std::string& tail) {
  return head + std::string(kColumns) + tail;
}

std::string SummarySql(const std::string& head, const std::string& tail) {
  std::string columns = kColumns;
  for (const char* big : {"order_json", "result_json"}) {
    columns.replace(columns.find(big), std::string(big).size(), "''");
  }
  return head + columns + tail;
}

Status MigrateComponent(SqliteConnection& conn, const std::string& component,
                        const std::string& what, int latest,
                        const std::vector<const char*>& upgrades) {
  Status s = conn.Exec("BEGIN IMMEDIATE");
  if (!s.ok()) return s;
  s = conn.Exec(
      "CREATE TABLE IF NOT EXISTS schema_versions (component TEXT PRIMARY KEY, "
      "version INTEGER NOT NULL)");
  std::int64_t version = 0;
  if (s.ok()) {
    Result<std::int64_t> found = QueryInt(
        conn, "SELECT COALESCE((SELECT version FROM schema_versions WHERE component = ?1), 0)",
        [&](ScopedStatement& st) { st.Bind(1, component); });
    if (found.ok()) version = *found;
    else s = found.status();
  }
  if (s.ok() && version > latest) {
    s = Status::FailedPrecondition(what + " schema version " + std::to_string(version) +
                                   " is newer than this build supports (" + std::to_string(latest) +
                                   ")");
  }
  // Each step upgrades one version, in order, inside this one transaction.
  for (std::int64_t v = version; s.ok() && v < latest; ++v) s = conn.Exec(upgrades[v]);
  if (s.ok()) s = conn.Exec("COMMIT");
  if (!s.ok() && !sqlite3_get_autocommit(conn.db())) (void)conn.Exec("ROLLBACK");
  return s;
}

}  // namespace jp::service::sqlite_rows
