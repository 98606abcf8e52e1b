// The SQLite tables of callback deliveries (JobStore::ClaimCallback), versioned apart from the
// job schema (schema_versions component "callbacks").
#pragma once

#include "service/store/sqlite_db.h"

namespace jp::service {

inline constexpr int kCallbackSchemaVersion = 1;

// Creates or migrates the job_callbacks table; needs the jobs table (MigrateJobSchema first).
Status MigrateCallbackSchema(SqliteConnection& conn);

}  // namespace jp::service
