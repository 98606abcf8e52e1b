#include "service/store/sqlite_job_schema.h"

#include <cstdint>
#include <string>

#include "service/store/sqlite_job_rows.h"

namespace jp::service {

namespace {

// Version 1: the jobs table, keyset indexes and the partial unique idempotency index.
constexpr char kSchemaV1[] = R"sql(
CREATE TABLE jobs (
  seq INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  status TEXT NOT NULL
    CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'canceled')),
  order_json TEXT NOT NULL,
  idempotency_key TEXT NOT NULL DEFAULT '',
  body_sha256 TEXT NOT NULL DEFAULT '',
  result_json TEXT NOT NULL DEFAULT '',
  error TEXT NOT NULL DEFAULT '',
  placed INTEGER NOT NULL DEFAULT 0,
  total INTEGER NOT NULL DEFAULT 0,
  created_at_ms INTEGER NOT NULL,
  started_at_ms INTEGER NOT NULL DEFAULT 0,
  finished_at_ms INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  lease_owner TEXT NOT NULL DEFAULT '',
  lease_expires_ms INTEGER NOT NULL DEFAULT 0,
  version INTEGER NOT NULL DEFAULT 1
);
CREATE UNIQUE INDEX jobs_idempotency_key ON jobs (idempotency_key) WHERE idempotency_key <> '';
CREATE INDEX jobs_status_created ON jobs (status, created_at_ms, seq);
CREATE INDEX jobs_created ON jobs (created_at_ms, seq);
PRAGMA user_version = 1;
)sql";

// Version 2: job kinds, typed copies of what listings show (filled from the stored orders of
// existing jobs), and the per-job event log, seeded with one "status" event per existing job.
constexpr char kSchemaV2[] = R"sql(
ALTER TABLE jobs ADD COLUMN kind TEXT NOT NULL DEFAULT 'pack' CHECK (kind IN ('pack', 'execute'));
ALTER TABLE jobs ADD COLUMN order_id TEXT NOT NULL DEFAULT '';
ALTER TABLE jobs ADD COLUMN planner TEXT NOT NULL DEFAULT '';
ALTER TABLE jobs ADD COLUMN units INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN event_seq INTEGER NOT NULL DEFAULT 0;
UPDATE jobs SET units = total,
  order_id = CASE WHEN json_valid(order_json) AND json_type(order_json, '$.order_id') = 'text'
                  THEN json_extract(order_json, '$.order_id') ELSE '' END,
  planner = CASE WHEN NOT json_valid(order_json) THEN ''
                 WHEN json_type(order_json, '$.planner') = 'text'
                 THEN json_extract(order_json, '$.planner')
                 WHEN json_type(order_json, '$.planner') IS NULL THEN 'jampack' ELSE '' END;
-- job_id is the job's row key (jobs.seq), not its public id: keys grow with time, so a new
-- job's events are appended at the end of the table instead of at a random place (public ids
-- are random), which would cost a page write per event and halve Create's throughput.
CREATE TABLE job_events (
  job_id INTEGER NOT NULL,
  seq INTEGER NOT NULL,
  type TEXT NOT NULL,
  payload TEXT NOT NULL,
  at INTEGER NOT NULL,
  PRIMARY KEY (job_id, seq)
) WITHOUT ROWID;
INSERT INTO job_events (job_id, seq, type, payload, at)
  SELECT seq, 1, 'status',
         json_object('status', status, 'placed', placed, 'total', total, 'attempts', attempts,
                     'started_at_ms', started_at_ms, 'finished_at_ms', finished_at_ms,
                     'error', error,
                     'cancel_requested',
                     json(CASE WHEN cancel_requested THEN 'true' ELSE 'false' END),
                     'version', version),
         MAX(created_at_ms, started_at_ms, finished_at_ms)
  FROM jobs;
UPDATE jobs SET event_seq = 1;
PRAGMA user_version = 2;
)sql";

// Version 3: owners (the creating API key's id; '' for jobs from before keys, which only an
// admin key sees once keys are on). Idempotency-Keys become unique per owner, so one tenant's
// key never finds (or reveals) another's job; listings filter by owner on their own index.
constexpr char kSchemaV3[] = R"sql(
ALTER TABLE jobs ADD COLUMN owner TEXT NOT NULL DEFAULT '';
DROP INDEX jobs_idempotency_key;
CREATE UNIQUE INDEX jobs_idempotency_key ON jobs (owner, idempotency_key)
  WHERE idempotency_key <> '';
CREATE INDEX jobs_owner_created ON jobs (owner, created_at_ms, seq);
PRAGMA user_version = 3;
)sql";

}  // namespace

Status ConfigureJobConnection(SqliteConnection& conn) {
  // busy_timeout first: a second process (or the other connection) may hold the lock briefly.
  for (const char* pragma : {"PRAGMA busy_timeout = 5000", "PRAGMA journal_mode = WAL",
                             "PRAGMA synchronous = FULL", "PRAGMA foreign_keys = ON"}) {
    Status s = conn.Exec(pragma);
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

Status MigrateJobSchema(SqliteConnection& conn) {
  Status s = conn.Exec("BEGIN IMMEDIATE");
  if (!s.ok()) return s;
  Result<std::int64_t> version =
      sqlite_rows::QueryInt(conn, "PRAGMA user_version", sqlite_rows::kNoBind);
  if (!version.ok()) {
    (void)conn.Exec("ROLLBACK");
    return version.status();
  }
  if (*version > kJobSchemaVersion) {
    (void)conn.Exec("ROLLBACK");
    return Status::FailedPrecondition("job database schema version " + std::to_string(*version) +
                                      " is newer than this build supports (" +
                                      std::to_string(kJobSchemaVersion) + ")");
  }
  // Each step upgrades one version, in order, inside this one transaction.
  if (*version < 1) s = conn.Exec(kSchemaV1);
  if (s.ok() && *version < 2) s = conn.Exec(kSchemaV2);
  if (s.ok() && *version < 3) s = conn.Exec(kSchemaV3);
  if (s.ok()) s = conn.Exec("COMMIT");
  if (!s.ok()) (void)conn.Exec("ROLLBACK");
  return s;
}

}  // namespace jp::service
