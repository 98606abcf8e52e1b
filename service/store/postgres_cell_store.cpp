#include "service/store/postgres_cell_store.h"

#include <climits>

namespace jp::service {

namespace {

// Version 1: cells with their learned offset, and live cells' observations (pose_json '' while
// the worker waits for it).
constexpr char kCellSchemaV1[] = R"sql(
CREATE TABLE cells (
  seq BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  cell_json TEXT NOT NULL,
  created_at_ms BIGINT NOT NULL,
  offset_x DOUBLE PRECISION NOT NULL DEFAULT 0,
  offset_y DOUBLE PRECISION NOT NULL DEFAULT 0,
  offset_z DOUBLE PRECISION NOT NULL DEFAULT 0,
  offset_yaw DOUBLE PRECISION NOT NULL DEFAULT 0,
  offset_updated_at_ms BIGINT NOT NULL DEFAULT 0,
  executions BIGINT NOT NULL DEFAULT 0,
  owner TEXT NOT NULL DEFAULT ''
);
CREATE INDEX cells_created ON cells (created_at_ms, seq);
CREATE INDEX cells_owner_created ON cells (owner, created_at_ms, seq);
CREATE TABLE observations (
  execution_id TEXT NOT NULL,
  bin BIGINT NOT NULL,
  step BIGINT NOT NULL,
  attempt BIGINT NOT NULL,
  pose_json TEXT NOT NULL DEFAULT '',
  awaited_at_ms BIGINT NOT NULL,
  received_at_ms BIGINT NOT NULL DEFAULT 0,
  PRIMARY KEY (execution_id, bin, step, attempt)
);
)sql";

// Version 2: answers to observations kept under their Idempotency-Key, per execution.
constexpr char kCellSchemaV2[] = R"sql(
CREATE TABLE observation_answers (
  execution_id TEXT NOT NULL,
  idempotency_key TEXT NOT NULL,
  body_sha256 TEXT NOT NULL,
  status INTEGER NOT NULL,
  answer TEXT NOT NULL,
  created_at_ms BIGINT NOT NULL,
  PRIMARY KEY (execution_id, idempotency_key)
);
)sql";

constexpr char kCellColumns[] =
    "SELECT id, cell_json, created_at_ms, offset_x, offset_y, offset_z, offset_yaw, "
    "offset_updated_at_ms, executions, seq, owner FROM cells ";
constexpr char kKeyMatch[] = "execution_id = $1 AND bin = $2 AND step = $3 AND attempt = $4";

CellRecord ToCell(const PgRows& rows, int r) {
  CellRecord c;
  c.id = rows.Text(r, 0);
  c.cell_json = rows.Text(r, 1);
  c.created_at_ms = rows.Int(r, 2);
  c.offset = {rows.Double(r, 3), rows.Double(r, 4), rows.Double(r, 5),
              rows.Double(r, 6), rows.Int(r, 7),    rows.Int(r, 8)};
  c.owner = rows.Text(r, 10);
  return c;
}

std::vector<PgParam> KeyParams(const ObservationKey& key) {
  return {key.execution_id, ToPgParam(key.bin), ToPgParam(key.step), ToPgParam(key.attempt)};
}

}  // namespace

Result<std::unique_ptr<PostgresCellStore>> PostgresCellStore::Open(const std::string& url, Env& env,
                                                                   int connections) {
  auto pool = std::make_unique<PgPool>(url, connections);
  if (Status s = PgMigrate(*pool, "cells", "cell", kPostgresCellSchemaVersion,
                           {kCellSchemaV1, kCellSchemaV2});
      !s.ok()) {
    return s;
  }
  return std::unique_ptr<PostgresCellStore>(new PostgresCellStore(env, std::move(pool)));
}

Status PostgresCellStore::Query(const std::string& sql, const std::vector<PgParam>& params,
                                const std::function<Status(const PgRows&)>& use) {
  return pool_->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> rows = conn.QueryParams(sql, params);
    return rows.ok() ? use(*rows) : rows.status();
  });
}

Result<CellRecord> PostgresCellStore::DoCreate(const std::string& cell_json, std::int64_t now_ms,
                                               const std::string& owner) {
  CellRecord record;
  record.owner = owner;
  record.id = NewCellId(env());
  record.cell_json = cell_json;
  record.created_at_ms = now_ms;
  Status s = Query(
      "INSERT INTO cells (id, cell_json, created_at_ms, owner) VALUES ($1, $2, $3, $4)",
      {record.id, cell_json, ToPgParam(now_ms), owner}, [](const PgRows&) { return Status::Ok(); });
  if (!s.ok()) return s;
  return record;
}

Result<CellRecord> PostgresCellStore::DoGet(const std::string& id) {
  std::optional<CellRecord> found;
  Status s = Query(std::string(kCellColumns) + "WHERE id = $1", {id}, [&](const PgRows& rows) {
    if (!rows.empty()) found = ToCell(rows, 0);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (!found) return Status::NotFound("no cell " + id);
  return std::move(*found);
}

Result<std::string> PostgresCellStore::DoOwnerOf(const std::string& id) {
  return PgOwnerOf(*pool_, "cells", "cell", id);
}

Result<CellPage> PostgresCellStore::DoList(int limit, const std::optional<std::string>& owner,
                                           std::optional<PageCursor> after) {
  const PageCursor from = after.value_or(PageCursor{INT64_MAX, INT64_MAX});
  CellPage page;
  std::vector<PgParam> params = {ToPgParam(from.created_at_ms), ToPgParam(from.seq),
                                 ToPgParam(limit + 1)};
  if (owner) params.push_back(*owner);
  // One more than asked tells whether another page follows; an owner's listing walks
  // cells_owner_created.
  Status s = Query(
      std::string(kCellColumns) + "WHERE (created_at_ms, seq) < ($1::bigint, $2::bigint)" +
          (owner ? " AND owner = $4" : "") + " ORDER BY created_at_ms DESC, seq DESC LIMIT $3",
      params, [&](const PgRows& rows) {
        for (int r = 0; r < rows.size() && r < limit; ++r) {
          page.cells.push_back(ToCell(rows, r));
        }
        if (rows.size() > limit) {
          page.next_page_token = EncodePageToken({rows.Int(limit - 1, 2), rows.Int(limit - 1, 9)});
        }
        return Status::Ok();
      });
  if (!s.ok()) return s;
  return page;
}

Status PostgresCellStore::DoSetOffset(const std::string& id, const CellOffset& o,
                                      std::int64_t now_ms) {
  return Query(
      "UPDATE cells SET offset_x = $2, offset_y = $3, offset_z = $4, offset_yaw = $5, "
      "offset_updated_at_ms = $6, executions = executions + 1 WHERE id = $1",
      {id, ToPgParam(o.x), ToPgParam(o.y), ToPgParam(o.z), ToPgParam(o.yaw), ToPgParam(now_ms)},
      [&](const PgRows& rows) {
        return rows.affected() == 1 ? Status::Ok() : Status::NotFound("no cell " + id);
      });
}

Status PostgresCellStore::DoDelete(const std::string& id) {
  return Query("DELETE FROM cells WHERE id = $1", {id}, [&](const PgRows& rows) {
    return rows.affected() == 1 ? Status::Ok() : Status::NotFound("no cell " + id);
  });
}

Status PostgresCellStore::DoAwait(const ObservationKey& key, std::int64_t now_ms) {
  std::vector<PgParam> params = KeyParams(key);
  params.push_back(ToPgParam(now_ms));
  return Query(
      "INSERT INTO observations (execution_id, bin, step, attempt, awaited_at_ms) "
      "VALUES ($1, $2, $3, $4, $5) ON CONFLICT DO NOTHING",
      params, [](const PgRows&) { return Status::Ok(); });
}

Result<ObservationPosted> PostgresCellStore::DoPost(const ObservationKey& key,
                                                    const std::string& pose_json,
                                                    std::int64_t now_ms) {
  std::vector<PgParam> params = KeyParams(key);
  params.push_back(pose_json);
  params.push_back(ToPgParam(now_ms));
  Result<ObservationPosted> out = Status::Internal("no answer");
  // The conditional UPDATE locks the row: of two concurrent posts one fills it in, the other
  // then reads the pose it stored.
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    Result<PgRows> changed = conn.QueryParams(
        std::string("UPDATE observations SET pose_json = $5, received_at_ms = $6 WHERE ") +
            kKeyMatch + " AND pose_json = ''",
        params);
    if (!changed.ok()) return changed.status();
    if (changed->affected() == 1) {
      out = ObservationPosted::kAccepted;
      return Status::Ok();
    }
    Result<PgRows> row = conn.QueryParams(
        std::string("SELECT pose_json FROM observations WHERE ") + kKeyMatch, KeyParams(key));
    if (!row.ok()) return row.status();
    if (row->empty()) out = Status::FailedPrecondition("this observation is not awaited");
    else if (row->Text(0, 0) == pose_json) out = ObservationPosted::kReplayed;
    else out = Status::AlreadyExists("another pose was received for this observation");
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return out;
}

Result<std::optional<ObservationKey>> PostgresCellStore::DoPending(
    const std::string& execution_id) {
  std::optional<ObservationKey> pending;
  Status s = Query(
      "SELECT bin, step, attempt FROM observations WHERE execution_id = $1 AND pose_json = '' "
      "ORDER BY bin, step, attempt LIMIT 1",
      {execution_id}, [&](const PgRows& rows) {
        if (!rows.empty()) {
          pending = ObservationKey{execution_id, rows.Int(0, 0), rows.Int(0, 1), rows.Int(0, 2)};
        }
        return Status::Ok();
      });
  if (!s.ok()) return s;
  return pending;
}

Result<std::string> PostgresCellStore::DoReadObservation(const ObservationKey& key) {
  std::optional<std::string> pose;
  Status s = Query(std::string("SELECT pose_json FROM observations WHERE ") + kKeyMatch,
                   KeyParams(key), [&](const PgRows& rows) {
                     if (!rows.empty()) pose = rows.Text(0, 0);
                     return Status::Ok();
                   });
  if (!s.ok()) return s;
  if (!pose) return Status::NotFound("this observation is not awaited");
  return std::move(*pose);
}

Status PostgresCellStore::DoDeleteObservations(const std::string& execution_id) {
  for (const char* sql : {"DELETE FROM observations WHERE execution_id = $1",
                          "DELETE FROM observation_answers WHERE execution_id = $1"}) {
    Status s = Query(sql, {execution_id}, [](const PgRows&) { return Status::Ok(); });
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

Result<bool> PostgresCellStore::DoInsertAnswer(const std::string& execution_id,
                                               const std::string& key,
                                               const ObservationAnswer& answer,
                                               std::int64_t now_ms) {
  bool inserted = false;
  Status s = Query(
      "INSERT INTO observation_answers (execution_id, idempotency_key, body_sha256, status, "
      "answer, created_at_ms) VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT DO NOTHING",
      {execution_id, key, answer.body_sha256, ToPgParam(static_cast<std::int64_t>(answer.status)),
       answer.body, ToPgParam(now_ms)},
      [&](const PgRows& rows) {
        inserted = rows.affected() == 1;
        return Status::Ok();
      });
  if (!s.ok()) return s;
  return inserted;
}

Result<std::optional<ObservationAnswer>> PostgresCellStore::DoReadAnswer(
    const std::string& execution_id, const std::string& key) {
  std::optional<ObservationAnswer> answer;
  Status s = Query(
      "SELECT body_sha256, status, answer FROM observation_answers WHERE execution_id = $1 AND "
      "idempotency_key = $2",
      {execution_id, key}, [&](const PgRows& rows) {
        if (!rows.empty()) {
          answer =
              ObservationAnswer{rows.Text(0, 0), static_cast<int>(rows.Int(0, 1)), rows.Text(0, 2)};
        }
        return Status::Ok();
      });
  if (!s.ok()) return s;
  return answer;
}

}  // namespace jp::service
