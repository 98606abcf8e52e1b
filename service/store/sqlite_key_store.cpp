#include "service/store/sqlite_key_store.h"

#include "service/store/sqlite_job_rows.h"
#include "service/store/sqlite_job_schema.h"

namespace jp::service {

using sqlite_rows::Execute;
using sqlite_rows::kNoBind;
using sqlite_rows::QueryInt;

namespace {

// Version 1: keys by digest (unique: the lookup of every request), names unique among active keys.
constexpr char kKeySchemaV1[] = R"sql(
CREATE TABLE api_keys (
  seq INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  name TEXT NOT NULL,
  scope TEXT NOT NULL CHECK (scope IN ('orders', 'admin')),
  key_sha256 TEXT NOT NULL UNIQUE,
  created_at_ms INTEGER NOT NULL,
  revoked_at_ms INTEGER NOT NULL DEFAULT 0
);
CREATE UNIQUE INDEX api_keys_active_name ON api_keys (name) WHERE revoked_at_ms = 0;
INSERT INTO schema_versions (component, version) VALUES ('keys', 1)
  ON CONFLICT (component) DO UPDATE SET version = 1;
)sql";

constexpr char kKeyColumns[] = "id, name, scope, key_sha256, created_at_ms, revoked_at_ms";

}  // namespace

Status MigrateKeySchema(SqliteConnection& conn) {
  return sqlite_rows::MigrateComponent(conn, "keys", "key", kKeySchemaVersion, {kKeySchemaV1});
}

Result<std::unique_ptr<SqliteKeyStore>> SqliteKeyStore::Open(const std::string& path, Env& env) {
  Result<std::unique_ptr<SqliteConnection>> conn = SqliteConnection::Open(path);
  if (!conn.ok()) return conn.status();
  Status s = ConfigureJobConnection(**conn);
  if (s.ok()) s = MigrateKeySchema(**conn);
  if (!s.ok()) return s;
  return std::unique_ptr<SqliteKeyStore>(new SqliteKeyStore(env, std::move(*conn)));
}

Result<std::vector<ApiKeyRecord>> SqliteKeyStore::Query(const std::string& tail,
                                                        const std::string& param) {
  Result<sqlite3_stmt*> stmt =
      conn_->Prepare(std::string("SELECT ") + kKeyColumns + " FROM api_keys " + tail);
  if (!stmt.ok()) return stmt.status();
  ScopedStatement st(*stmt);
  if (!param.empty()) st.Bind(1, param);
  std::vector<ApiKeyRecord> out;
  for (;;) {
    int rc = st.Step();
    if (rc == SQLITE_DONE) return out;
    if (rc != SQLITE_ROW) return SqliteError(conn_->db(), rc, "read keys");
    ApiKeyRecord k;
    k.id = st.Text(0);
    k.name = st.Text(1);
    k.scope = ParseKeyScope(st.Text(2)).value_or(KeyScope::kOrders);  // CHECK keeps it valid
    k.key_sha256 = st.Text(3);
    k.created_at_ms = st.Int(4);
    k.revoked_at_ms = st.Int(5);
    out.push_back(std::move(k));
  }
}

Result<ApiKeyRecord> SqliteKeyStore::DoCreate(const ApiKeyRecord& key) {
  std::lock_guard<std::mutex> lock(mu_);
  Status s = conn_->Exec("BEGIN IMMEDIATE");
  if (!s.ok()) return s;
  // The checks and the insert in one write transaction: two CLIs racing cannot pass the bound.
  auto body = [&]() -> Status {
    Result<std::int64_t> active =
        QueryInt(*conn_, "SELECT COUNT(*) FROM api_keys WHERE revoked_at_ms = 0", kNoBind);
    if (!active.ok()) return active.status();
    if (*active >= kMaxActiveKeys) {
      return Status::ResourceExhausted(std::to_string(kMaxActiveKeys) +
                                       " keys are active, the most there may be");
    }
    Result<std::int64_t> clash =
        QueryInt(*conn_, "SELECT COUNT(*) FROM api_keys WHERE revoked_at_ms = 0 AND name = ?1",
                 [&](ScopedStatement& st) { st.Bind(1, key.name); });
    if (!clash.ok()) return clash.status();
    if (*clash > 0)
      return Status::AlreadyExists("an active key is already named '" + key.name + "'");
    Result<std::int64_t> known =
        QueryInt(*conn_, "SELECT COUNT(*) FROM api_keys WHERE key_sha256 = ?1",
                 [&](ScopedStatement& st) { st.Bind(1, key.key_sha256); });
    if (!known.ok()) return known.status();
    if (*known > 0) return Status::AlreadyExists("this key is already known");
    Result<std::int64_t> inserted = Execute(
        *conn_,
        "INSERT INTO api_keys (id, name, scope, key_sha256, created_at_ms) "
        "VALUES (?1, ?2, ?3, ?4, ?5)",
        [&](ScopedStatement& st) {
          st.Bind(1, key.id).Bind(2, key.name).Bind(3, std::string(KeyScopeName(key.scope)));
          st.Bind(4, key.key_sha256).Bind(5, key.created_at_ms);
        });
    return inserted.ok() ? Status::Ok() : inserted.status();
  };
  s = body();
  if (s.ok()) s = conn_->Exec("COMMIT");
  if (!s.ok() && !sqlite3_get_autocommit(conn_->db())) (void)conn_->Exec("ROLLBACK");
  if (!s.ok()) return s;
  return key;
}

Result<ApiKeyRecord> SqliteKeyStore::DoFindByHash(const std::string& key_sha256) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::vector<ApiKeyRecord>> rows = Query("WHERE key_sha256 = ?1", key_sha256);
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return Status::NotFound("no such key");
  return std::move(rows->front());
}

Result<std::vector<ApiKeyRecord>> SqliteKeyStore::DoList() {
  std::lock_guard<std::mutex> lock(mu_);
  return Query("ORDER BY seq", "");
}

Result<ApiKeyRecord> SqliteKeyStore::DoRevoke(const std::string& id, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  Result<std::int64_t> changed =
      Execute(*conn_, "UPDATE api_keys SET revoked_at_ms = ?2 WHERE id = ?1 AND revoked_at_ms = 0",
              [&](ScopedStatement& st) { st.Bind(1, id).Bind(2, now_ms); });
  if (!changed.ok()) return changed.status();
  Result<std::vector<ApiKeyRecord>> rows = Query("WHERE id = ?1", id);
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return Status::NotFound("no key " + id);
  return std::move(rows->front());
}

}  // namespace jp::service
