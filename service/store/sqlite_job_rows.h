// Mapping between the `jobs` table and Job, and the few statement shapes the SQLite store uses
// (all through the connection's prepared-statement cache).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "service/store/job.h"
#include "service/store/sqlite_db.h"

namespace jp::service::sqlite_rows {

// Every column of a job row, in RowToJob's order; `seq` (the keyset tie-breaker) comes last.
extern const char kColumns[];

struct Row {
  Job job;
  std::int64_t seq = 0;
};

using Binder = std::function<void(ScopedStatement&)>;
extern const Binder kNoBind;

// head + kColumns + tail, e.g. Sql("SELECT ", " FROM jobs WHERE id = ?1").
std::string Sql(const std::string& head, const std::string& tail = "");
// The same with empty strings in place of order_json and result_json (listings).
std::string SummarySql(const std::string& head, const std::string& tail = "");
// Runs `sql` to completion, collecting every returned job row (queries or RETURNING updates).
Result<std::vector<Row>> QueryJobs(SqliteConnection& conn, const std::string& sql,
                                   const Binder& bind);
// Runs a statement without results; returns the number of rows it changed.
Result<std::int64_t> Execute(SqliteConnection& conn, const std::string& sql, const Binder& bind);
// The first column of the first row.
Result<std::int64_t> QueryInt(SqliteConnection& conn, const std::string& sql, const Binder& bind);
// The first column of the first row as text; nullopt when there is no row.
Result<std::optional<std::string>> QueryOptionalText(SqliteConnection& conn, const std::string& sql,
                                                     const Binder& bind);

// Brings `component`'s tables (its row in schema_versions) to `latest` in one transaction:
// `upgrades[v]` moves version v to v + 1 (and records it); a database newer than `latest` is
// kFailedPrecondition, naming `what` ("cell", "session").
Status MigrateComponent(SqliteConnection& conn, const std::string& component,
                        const std::string& what, int latest,
                        const std::vector<const char*>& upgrades);

}  // namespace jp::service::sqlite_rows
