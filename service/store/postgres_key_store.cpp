#include "service/store/postgres_key_store.h"

namespace jp::service {

namespace {

// Version 1: keys by digest (unique: the lookup of every request), names unique among active
// keys.
constexpr char kKeySchemaV1[] = R"sql(
CREATE TABLE api_keys (
  seq BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  name TEXT NOT NULL,
  scope TEXT NOT NULL CHECK (scope IN ('orders', 'admin')),
  key_sha256 TEXT NOT NULL UNIQUE,
  created_at_ms BIGINT NOT NULL,
  revoked_at_ms BIGINT NOT NULL DEFAULT 0
);
CREATE UNIQUE INDEX api_keys_active_name ON api_keys (name) WHERE revoked_at_ms = 0;
)sql";

constexpr char kSelectKeys[] =
    "SELECT id, name, scope, key_sha256, created_at_ms, revoked_at_ms FROM api_keys ";

std::vector<ApiKeyRecord> ToKeys(const PgRows& rows) {
  std::vector<ApiKeyRecord> out;
  for (int r = 0; r < rows.size(); ++r) {
    ApiKeyRecord k;
    k.id = rows.Text(r, 0);
    k.name = rows.Text(r, 1);
    k.scope = ParseKeyScope(rows.Text(r, 2)).value_or(KeyScope::kOrders);  // CHECK keeps it
    k.key_sha256 = rows.Text(r, 3);
    k.created_at_ms = rows.Int(r, 4);
    k.revoked_at_ms = rows.Int(r, 5);
    out.push_back(std::move(k));
  }
  return out;
}

}  // namespace

Result<std::unique_ptr<PostgresKeyStore>> PostgresKeyStore::Open(const std::string& url, Env& env,
                                                                 int connections) {
  auto pool = std::make_unique<PgPool>(url, connections);
  if (Status s = PgMigrate(*pool, "keys", "key", kPostgresKeySchemaVersion, {kKeySchemaV1});
      !s.ok()) {
    return s;
  }
  return std::unique_ptr<PostgresKeyStore>(new PostgresKeyStore(env, std::move(pool)));
}

Result<ApiKeyRecord> PostgresKeyStore::DoCreate(const ApiKeyRecord& key) {
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    Result<PgRows> locked =
        conn.Query("SELECT pg_advisory_xact_lock(hashtext(current_schema() || '.jp_keys'))");
    if (!locked.ok()) return locked.status();
    Result<PgRows> counts = conn.Query(
        "SELECT COUNT(*) FILTER (WHERE revoked_at_ms = 0), "
        "COUNT(*) FILTER (WHERE revoked_at_ms = 0 AND name = $1), "
        "COUNT(*) FILTER (WHERE key_sha256 = $2) FROM api_keys",
        key.name, key.key_sha256);
    if (!counts.ok()) return counts.status();
    if (counts->Int(0, 0) >= kMaxActiveKeys) {
      return Status::ResourceExhausted(std::to_string(kMaxActiveKeys) +
                                       " keys are active, the most there may be");
    }
    if (counts->Int(0, 1) > 0) {
      return Status::AlreadyExists("an active key is already named '" + key.name + "'");
    }
    if (counts->Int(0, 2) > 0) return Status::AlreadyExists("this key is already known");
    Result<PgRows> inserted = conn.Query(
        "INSERT INTO api_keys (id, name, scope, key_sha256, created_at_ms) "
        "VALUES ($1, $2, $3, $4, $5)",
        key.id, key.name, std::string(KeyScopeName(key.scope)), key.key_sha256, key.created_at_ms);
    return inserted.ok() ? Status::Ok() : inserted.status();
  });
  if (!s.ok()) return s;
  return key;
}

Result<ApiKeyRecord> PostgresKeyStore::DoFindByHash(const std::string& key_sha256) {
  std::vector<ApiKeyRecord> keys;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> rows =
        conn.Query(std::string(kSelectKeys) + "WHERE key_sha256 = $1", key_sha256);
    if (!rows.ok()) return rows.status();
    keys = ToKeys(*rows);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (keys.empty()) return Status::NotFound("no such key");
  return std::move(keys.front());
}

Result<std::vector<ApiKeyRecord>> PostgresKeyStore::DoList() {
  std::vector<ApiKeyRecord> keys;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> rows = conn.Query(std::string(kSelectKeys) + "ORDER BY seq");
    if (!rows.ok()) return rows.status();
    keys = ToKeys(*rows);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return keys;
}

Result<ApiKeyRecord> PostgresKeyStore::DoRevoke(const std::string& id, std::int64_t now_ms) {
  std::vector<ApiKeyRecord> keys;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    // Revoked once: a second revocation keeps the first time.
    Result<PgRows> rows = conn.Query(
        "WITH revoked AS (UPDATE api_keys SET revoked_at_ms = $2 WHERE id = $1 "
        "AND revoked_at_ms = 0 RETURNING id, name, scope, key_sha256, created_at_ms, "
        "revoked_at_ms) SELECT * FROM revoked UNION ALL " +
            std::string(kSelectKeys) + "WHERE id = $1 AND NOT EXISTS (SELECT 1 FROM revoked)",
        id, now_ms);
    if (!rows.ok()) return rows.status();
    keys = ToKeys(*rows);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (keys.empty()) return Status::NotFound("no key " + id);
  return std::move(keys.front());
}

}  // namespace jp::service
