// The SQLite job database's connection settings and schema, created or migrated on open and
// versioned with PRAGMA user_version.
#pragma once

#include "service/store/sqlite_db.h"

namespace jp::service {

inline constexpr int kJobSchemaVersion = 3;

// busy_timeout, WAL and synchronous=FULL (a committed job survives a crash or power loss).
Status ConfigureJobConnection(SqliteConnection& conn);
// Brings the schema to kJobSchemaVersion; refuses a database written by a newer build.
Status MigrateJobSchema(SqliteConnection& conn);

}  // namespace jp::service
