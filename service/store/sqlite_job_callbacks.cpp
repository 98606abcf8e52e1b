#include "service/store/sqlite_job_callbacks.h"

#include "service/store/sqlite_job_rows.h"

namespace jp::service {
namespace {

// One row per pending delivery, deleted when it ends (delivered, given up, or its job deleted).
// due_ms stays NULL until the job finishes; the trigger sets it then, on whichever path
// finishes the job (Finish, a cancel, recovery), so none of them has to remember callbacks.
constexpr char kCallbackSchemaV1[] = R"sql(
CREATE TABLE job_callbacks (
  job_id INTEGER PRIMARY KEY REFERENCES jobs (seq) ON DELETE CASCADE,
  url TEXT NOT NULL,
  attempts INTEGER NOT NULL DEFAULT 0,
  due_ms INTEGER,
  claimed_by TEXT NOT NULL DEFAULT ''
);
CREATE INDEX job_callbacks_due ON job_callbacks (due_ms) WHERE due_ms IS NOT NULL;
CREATE TRIGGER job_callbacks_due_on_finish AFTER UPDATE OF status ON jobs
  WHEN NEW.status IN ('succeeded', 'failed', 'canceled')
   AND OLD.status NOT IN ('succeeded', 'failed', 'canceled')
BEGIN
  UPDATE job_callbacks SET due_ms = NEW.finished_at_ms WHERE job_id = NEW.seq AND due_ms IS NULL;
END;
INSERT INTO schema_versions (component, version) VALUES ('callbacks', 1);
)sql";

}  // namespace

Status MigrateCallbackSchema(SqliteConnection& conn) {
  return sqlite_rows::MigrateComponent(conn, "callbacks", "callback", kCallbackSchemaVersion,
                                       {kCallbackSchemaV1});
}

}  // namespace jp::service
