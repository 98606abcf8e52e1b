#include "service/store/postgres_job_store.h"

#include <utility>
#include <vector>

#include "service/store/job_id.h"
#include "service/store/page_token.h"
#include "service/store/sqlite_job_rows.h"

namespace jp::service {

// The column lists (and the summary variant without the two big documents) are SQL both
// databases accept: one definition, in sqlite_job_rows.
using sqlite_rows::Sql;
using sqlite_rows::SummarySql;

namespace {

// Version 1: the jobs table as SQLite's schema v2 has it, and the event log (a job's events go
// with it: ON DELETE CASCADE).
constexpr char kJobSchemaV1[] = R"sql(
CREATE TABLE jobs (
  seq BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  kind TEXT NOT NULL DEFAULT 'pack' CHECK (kind IN ('pack', 'execute')),
  status TEXT NOT NULL
    CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'canceled')),
  order_json TEXT NOT NULL,
  order_id TEXT NOT NULL DEFAULT '',
  planner TEXT NOT NULL DEFAULT '',
  units BIGINT NOT NULL DEFAULT 0,
  idempotency_key TEXT NOT NULL DEFAULT '',
  body_sha256 TEXT NOT NULL DEFAULT '',
  result_json TEXT NOT NULL DEFAULT '',
  error TEXT NOT NULL DEFAULT '',
  placed BIGINT NOT NULL DEFAULT 0,
  total BIGINT NOT NULL DEFAULT 0,
  created_at_ms BIGINT NOT NULL,
  started_at_ms BIGINT NOT NULL DEFAULT 0,
  finished_at_ms BIGINT NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  cancel_requested INTEGER NOT NULL DEFAULT 0 CHECK (cancel_requested IN (0, 1)),
  lease_owner TEXT NOT NULL DEFAULT '',
  lease_expires_ms BIGINT NOT NULL DEFAULT 0,
  version BIGINT NOT NULL DEFAULT 1,
  event_seq BIGINT NOT NULL DEFAULT 0,
  owner TEXT NOT NULL DEFAULT ''
);
-- Idempotency-Keys are per owner (tenant); a tenant's listing walks jobs_owner_created.
CREATE UNIQUE INDEX jobs_idempotency_key ON jobs (owner, idempotency_key)
  WHERE idempotency_key <> '';
CREATE INDEX jobs_owner_created ON jobs (owner, created_at_ms, seq);
CREATE INDEX jobs_status_created ON jobs (status, created_at_ms, seq);
CREATE INDEX jobs_created ON jobs (created_at_ms, seq);
CREATE INDEX jobs_running_lease ON jobs (lease_expires_ms) WHERE status = 'running';
CREATE TABLE job_events (
  job_seq BIGINT NOT NULL REFERENCES jobs (seq) ON DELETE CASCADE,
  seq BIGINT NOT NULL,
  type TEXT NOT NULL,
  payload TEXT NOT NULL,
  at BIGINT NOT NULL,
  PRIMARY KEY (job_seq, seq)
);
)sql";

// The "callbacks" component, versioned apart from the jobs (as SQLite's is): one row per pending
// delivery, deleted when it ends (delivered, given up, or its job deleted). due_ms stays NULL
// until the job finishes; the trigger sets it then, on whichever path finishes the job (Finish,
// a cancel, recovery), so none of them has to remember callbacks. claimed_by with due_ms in the
// future is a lease: ClaimCallback moves due_ms to the lease's end.
constexpr char kCallbackSchemaV1[] = R"sql(
CREATE TABLE job_callbacks (
  job_seq BIGINT PRIMARY KEY REFERENCES jobs (seq) ON DELETE CASCADE,
  url TEXT NOT NULL,
  attempts INTEGER NOT NULL DEFAULT 0,
  due_ms BIGINT,
  claimed_by TEXT NOT NULL DEFAULT ''
);
CREATE INDEX job_callbacks_due ON job_callbacks (due_ms, job_seq) WHERE due_ms IS NOT NULL;
CREATE FUNCTION job_callbacks_due_on_finish() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  UPDATE job_callbacks SET due_ms = NEW.finished_at_ms WHERE job_seq = NEW.seq AND due_ms IS NULL;
  RETURN NULL;
END $$;
CREATE TRIGGER job_callbacks_due_on_finish AFTER UPDATE OF status ON jobs FOR EACH ROW
  WHEN (NEW.status IN ('succeeded', 'failed', 'canceled')
        AND OLD.status NOT IN ('succeeded', 'failed', 'canceled'))
  EXECUTE FUNCTION job_callbacks_due_on_finish();
)sql";

constexpr char kAbandonedMessage[] =
    " attempts: the worker stopped (crash or shutdown) while running it";
constexpr char kCanceledOnRecovery[] = "canceled; its worker stopped before it could finish";
constexpr char kCanceledQueued[] = "canceled before it started";

struct Row {
  Job job;
  std::int64_t seq = 0;  // the row key: job_events refer to it
};

constexpr int kSeqColumn = 23;

// The columns in sqlite_rows::kColumns' order.
std::vector<Row> ToJobs(const PgRows& rows) {
  std::vector<Row> out;
  out.reserve(static_cast<std::size_t>(rows.size()));
  for (int r = 0; r < rows.size(); ++r) {
    Job j;
    j.id = rows.Text(r, 0);
    j.status = ParseJobStatus(rows.Text(r, 1)).value_or(JobStatus::kFailed);  // CHECK keeps it
    j.order_json = rows.Text(r, 2);
    j.idempotency_key = rows.Text(r, 3);
    j.body_sha256 = rows.Text(r, 4);
    j.result_json = rows.Text(r, 5);
    j.error = rows.Text(r, 6);
    j.placed = rows.Int(r, 7);
    j.total = rows.Int(r, 8);
    j.created_at_ms = rows.Int(r, 9);
    j.started_at_ms = rows.Int(r, 10);
    j.finished_at_ms = rows.Int(r, 11);
    j.attempts = static_cast<int>(rows.Int(r, 12));
    j.cancel_requested = rows.Int(r, 13) != 0;
    j.lease_owner = rows.Text(r, 14);
    j.lease_expires_ms = rows.Int(r, 15);
    j.version = rows.Int(r, 16);
    j.kind = ParseJobKind(rows.Text(r, 17)).value_or(JobKind::kPack);
    j.order_id = rows.Text(r, 18);
    j.planner = rows.Text(r, 19);
    j.units = rows.Int(r, 20);
    j.event_seq = rows.Int(r, 21);
    j.owner = rows.Text(r, 22);
    out.push_back({std::move(j), rows.Int(r, kSeqColumn)});
  }
  return out;
}

template <typename... Args>
Result<std::vector<Row>> QueryJobs(PgConnection& conn, const std::string& sql,
                                   const Args&... args) {
  Result<PgRows> rows = conn.Query(sql, args...);
  if (!rows.ok()) return rows.status();
  return ToJobs(*rows);
}

// The "status" event of a change whose UPDATE already advanced event_seq (to job.event_seq).
Status LogStatus(PgConnection& conn, const Row& row, std::int64_t now_ms) {
  Result<PgRows> inserted = conn.Query(
      "INSERT INTO job_events (job_seq, seq, type, payload, at) VALUES ($1, $2, 'status', $3, $4)",
      row.seq, row.job.event_seq, StatusEventPayload(row.job), now_ms);
  return inserted.ok() ? Status::Ok() : inserted.status();
}

// Delivered to the listeners when the transaction commits (and only then).
Status NotifyQueued(PgConnection& conn, const std::string& channel) {
  Result<PgRows> sent = conn.Query("SELECT pg_notify($1, '')", channel);
  return sent.ok() ? Status::Ok() : sent.status();
}

// Why a conditional update on `id` matched nothing: kNotFound or kFailedPrecondition.
Status ExplainMiss(PgConnection& conn, const std::string& id, const std::string& worker) {
  Result<PgRows> row = conn.Query("SELECT status, lease_owner FROM jobs WHERE id = $1", id);
  if (!row.ok()) return row.status();
  if (row->empty()) return Status::NotFound("no job " + id);
  if (row->Text(0, 0) != "running") {
    return Status::FailedPrecondition("job " + id + " is " + row->Text(0, 0) + ", not running");
  }
  return Status::FailedPrecondition("job " + id + " is held by " + row->Text(0, 1) + ", not " +
                                    worker);
}

Result<std::optional<Job>> SelectOne(PgConnection& conn, const std::string& id) {
  Result<std::vector<Row>> rows = QueryJobs(conn, Sql("SELECT ", " FROM jobs WHERE id = $1"), id);
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return std::optional<Job>();
  return std::optional<Job>(std::move(rows->front().job));
}

}  // namespace

Result<std::unique_ptr<PostgresJobStore>> PostgresJobStore::Open(const std::string& url, Env& env,
                                                                 int connections) {
  auto pool = std::make_unique<PgPool>(url, connections);
  Status s = PgMigrate(*pool, "jobs", "job", kPostgresJobSchemaVersion, {kJobSchemaV1});
  if (s.ok()) {
    s = PgMigrate(*pool, "callbacks", "callback", kPostgresCallbackSchemaVersion,
                  {kCallbackSchemaV1});
  }
  if (!s.ok()) return s;
  std::string schema;
  s = pool->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> rows = conn.Query("SELECT current_schema()");
    if (!rows.ok()) return rows.status();
    schema = rows->Text(0, 0);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  // One channel per schema, so deployments (and tests) sharing a database do not wake each
  // other; channel names are at most 63 bytes.
  std::string channel = ("jp_queued_" + schema).substr(0, 63);
  return std::unique_ptr<PostgresJobStore>(
      new PostgresJobStore(env, std::move(pool), std::move(channel)));
}

PostgresJobStore::~PostgresJobStore() { SetQueuedHook({}); }

void PostgresJobStore::SetQueuedHook(std::function<void()> hook) {
  std::lock_guard<std::mutex> lock(hook_mu_);
  listener_.reset();  // joins the old thread: the old hook is not called after this
  if (hook) listener_ = std::make_unique<PgListener>(pool_->url(), channel_, std::move(hook));
}

Result<CreateResult> PostgresJobStore::DoCreate(const NewJob& job, std::int64_t max_queued) {
  CreateResult out;
  auto existing = [&](PgConnection& conn, bool* found) -> Status {
    Result<std::vector<Row>> rows =
        QueryJobs(conn,
                  Sql("SELECT ",
                      " FROM jobs WHERE owner = $1 AND idempotency_key = $2 "
                      "AND idempotency_key <> ''"),
                  job.owner, job.idempotency_key);
    if (!rows.ok()) return rows.status();
    *found = !rows->empty();
    if (!*found) return Status::Ok();
    Job& same_key = rows->front().job;
    if (same_key.body_sha256 != job.body_sha256) {
      return Status::AlreadyExists("Idempotency-Key \"" + job.idempotency_key +
                                   "\" was already used with a different body (job " + same_key.id +
                                   ")");
    }
    out = CreateResult{std::move(same_key), false};
    return Status::Ok();
  };
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    bool found = false;
    if (!job.idempotency_key.empty()) {
      if (Status st = existing(conn, &found); !st.ok() || found) return st;
    }
    if (max_queued > 0) {
      Result<PgRows> queued = conn.Query("SELECT COUNT(*) FROM jobs WHERE status = 'queued'");
      if (!queued.ok()) return queued.status();
      if (queued->Int(0, 0) >= max_queued) {
        return Status::ResourceExhausted("the queue is full (" + std::to_string(max_queued) +
                                         " jobs waiting)");
      }
    }
    // A concurrent Create with the same key (another replica) commits first: this insert then
    // does nothing, and the job it made is the answer.
    Result<std::vector<Row>> inserted = QueryJobs(
        conn,
        Sql("INSERT INTO jobs (id, status, order_json, idempotency_key, body_sha256, total, "
            "created_at_ms, version, kind, order_id, planner, units, event_seq, owner) "
            "VALUES ($1, 'queued', $2, $3, $4, $5, $6, 1, $7, $8, $9, $5, 1, $10) "
            "ON CONFLICT (owner, idempotency_key) WHERE idempotency_key <> '' DO NOTHING "
            "RETURNING "),
        NewJobId(env()), job.order_json, job.idempotency_key, job.body_sha256, job.total,
        job.now_ms, std::string(JobKindName(job.kind)), job.order_id, job.planner, job.owner);
    if (!inserted.ok()) return inserted.status();
    if (inserted->empty()) {
      if (Status st = existing(conn, &found); !st.ok()) return st;
      return found ? Status::Ok() : Status::Unavailable("postgres: a conflicting job vanished");
    }
    if (Status st = LogStatus(conn, inserted->front(), job.now_ms); !st.ok()) return st;
    if (!job.callback_url.empty()) {
      Result<PgRows> callback =
          conn.Query("INSERT INTO job_callbacks (job_seq, url) VALUES ($1, $2)",
                     inserted->front().seq, job.callback_url);
      if (!callback.ok()) return callback.status();
    }
    out = CreateResult{std::move(inserted->front().job), true};
    return NotifyQueued(conn, channel_);
  });
  if (!s.ok()) return s;
  return out;
}

Result<Job> PostgresJobStore::DoGet(const std::string& id) {
  std::optional<Job> job;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    Result<std::optional<Job>> found = SelectOne(conn, id);
    if (!found.ok()) return found.status();
    job = std::move(*found);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (!job) return Status::NotFound("no job " + id);
  return std::move(*job);
}

Result<std::string> PostgresJobStore::DoOwnerOf(const std::string& id) {
  return PgOwnerOf(*pool_, "jobs", "job", id);
}

Result<JobPage> PostgresJobStore::DoList(std::optional<JobStatus> status,
                                         const std::optional<std::string>& owner, int limit,
                                         std::optional<PageCursor> after) {
  std::vector<PgParam> params;
  std::vector<std::string> where;
  if (status) {
    params.push_back(std::string(JobStatusName(*status)));
    where.push_back("status = $" + std::to_string(params.size()));
  }
  if (owner) {
    params.push_back(*owner);
    where.push_back("owner = $" + std::to_string(params.size()));
  }
  if (after) {
    params.push_back(ToPgParam(after->created_at_ms));
    params.push_back(ToPgParam(after->seq));
    where.push_back("(created_at_ms, seq) < ($" + std::to_string(params.size() - 1) +
                    "::bigint, $" + std::to_string(params.size()) + "::bigint)");
  }
  params.push_back(ToPgParam(static_cast<std::int64_t>(limit) + 1));  // one more: is there more?
  std::string sql = SummarySql("SELECT ", " FROM jobs");
  for (std::size_t i = 0; i < where.size(); ++i) sql += (i == 0 ? " WHERE " : " AND ") + where[i];
  sql += " ORDER BY created_at_ms DESC, seq DESC LIMIT $" + std::to_string(params.size());
  std::vector<Row> rows;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> got = conn.QueryParams(sql, params);
    if (!got.ok()) return got.status();
    rows = ToJobs(*got);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  JobPage page;
  if (static_cast<int>(rows.size()) > limit) {
    rows.resize(static_cast<std::size_t>(limit));
    page.next_page_token = EncodePageToken({rows.back().job.created_at_ms, rows.back().seq});
  }
  for (Row& r : rows) page.jobs.push_back(std::move(r.job));
  return page;
}

Result<std::optional<Job>> PostgresJobStore::DoClaimNext(const std::string& worker,
                                                         std::int64_t lease_ms,
                                                         std::int64_t now_ms) {
  std::optional<Job> claimed;
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    claimed.reset();
    // SKIP LOCKED: a row another claimer holds is passed over, never waited for.
    Result<std::vector<Row>> rows = QueryJobs(
        conn,
        Sql("UPDATE jobs SET status = 'running', lease_owner = $1, lease_expires_ms = $2, "
            "attempts = attempts + 1, started_at_ms = $3, "
            "version = version + 1, event_seq = event_seq + 1 "
            "WHERE seq = (SELECT seq FROM jobs WHERE status = 'queued' "
            "ORDER BY created_at_ms, seq LIMIT 1 FOR UPDATE SKIP LOCKED) RETURNING "),
        worker, now_ms + lease_ms, now_ms);
    if (!rows.ok()) return rows.status();
    if (rows->empty()) return Status::Ok();
    if (Status st = LogStatus(conn, rows->front(), now_ms); !st.ok()) return st;
    claimed = std::move(rows->front().job);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return claimed;
}

Result<Job> PostgresJobStore::DoHeartbeat(const std::string& id, const std::string& worker,
                                          std::int64_t placed, std::int64_t total,
                                          std::int64_t lease_ms, std::int64_t now_ms) {
  Job out;
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    // The locked row's event_seq before the change (`before`) tells whether it earned an event.
    Result<PgRows> got = conn.Query(
        Sql("UPDATE jobs j SET placed = $3, total = $4, lease_expires_ms = $5, "
            "version = j.version + CASE WHEN j.placed <> $3 OR j.total <> $4 THEN 1 ELSE 0 END, "
            "event_seq = j.event_seq + CASE WHEN (j.placed <> $3 OR j.total <> $4) "
            "AND j.event_seq < $6 THEN 1 ELSE 0 END "
            "FROM (SELECT seq AS locked_seq, event_seq AS before FROM jobs WHERE id = $1 "
            "FOR UPDATE) o "
            "WHERE j.seq = o.locked_seq AND j.status = 'running' AND j.lease_owner = $2 "
            "RETURNING ",
            ", o.before"),
        id, worker, placed, total, now_ms + lease_ms, kMaxProgressEventSeq);
    if (!got.ok()) return got.status();
    if (got->empty()) return ExplainMiss(conn, id, worker);
    std::vector<Row> rows = ToJobs(*got);
    const std::int64_t before = got->Int(0, kSeqColumn + 1);
    out = rows.front().job;
    return out.event_seq != before ? LogStatus(conn, rows.front(), now_ms) : Status::Ok();
  });
  if (!s.ok()) return s;
  return out;
}

Status PostgresJobStore::DoFinish(const std::string& id, const std::string& worker,
                                  JobStatus status, const std::string& result_json,
                                  const std::string& error, std::int64_t now_ms) {
  return pool_->Transaction([&](PgConnection& conn) -> Status {
    // The summary columns only: the plan just written can be megabytes.
    Result<std::vector<Row>> changed = QueryJobs(
        conn,
        SummarySql("UPDATE jobs SET status = $3, result_json = $4, error = $5, "
                   "finished_at_ms = $6, lease_owner = '', lease_expires_ms = 0, "
                   "version = version + 1, event_seq = event_seq + 1 "
                   "WHERE id = $1 AND status = 'running' AND lease_owner = $2 RETURNING "),
        id, worker, std::string(JobStatusName(status)),
        status == JobStatus::kSucceeded ? result_json : std::string(),
        status == JobStatus::kSucceeded ? std::string() : error, now_ms);
    if (!changed.ok()) return changed.status();
    if (changed->size() != 1) return ExplainMiss(conn, id, worker);
    return LogStatus(conn, changed->front(), now_ms);
  });
}

Status PostgresJobStore::DoRequeue(const std::string& id, const std::string& worker,
                                   std::int64_t now_ms) {
  return pool_->Transaction([&](PgConnection& conn) -> Status {
    Result<std::vector<Row>> changed = QueryJobs(
        conn,
        SummarySql("UPDATE jobs SET status = 'queued', lease_owner = '', lease_expires_ms = 0, "
                   "placed = 0, started_at_ms = 0, attempts = GREATEST(attempts - 1, 0), "
                   "version = version + 1, event_seq = event_seq + 1 "
                   "WHERE id = $1 AND status = 'running' AND lease_owner = $2 RETURNING "),
        id, worker);
    if (!changed.ok()) return changed.status();
    if (changed->size() != 1) return ExplainMiss(conn, id, worker);
    if (Status st = LogStatus(conn, changed->front(), now_ms); !st.ok()) return st;
    return NotifyQueued(conn, channel_);
  });
}

Result<Job> PostgresJobStore::DoRequestCancel(const std::string& id, std::int64_t now_ms) {
  Job out;
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    Result<std::vector<Row>> rows =
        QueryJobs(conn,
                  Sql("UPDATE jobs SET status = 'canceled', error = $2, finished_at_ms = $3, "
                      "version = version + 1, event_seq = event_seq + 1 "
                      "WHERE id = $1 AND status = 'queued' RETURNING "),
                  id, std::string(kCanceledQueued), now_ms);
    if (!rows.ok()) return rows.status();
    if (rows->empty()) {
      rows = QueryJobs(conn,
                       Sql("UPDATE jobs SET cancel_requested = 1, version = version + 1, "
                           "event_seq = event_seq + 1 WHERE id = $1 "
                           "AND status = 'running' AND cancel_requested = 0 RETURNING "),
                       id);
      if (!rows.ok()) return rows.status();
    }
    if (!rows->empty()) {
      out = rows->front().job;
      return LogStatus(conn, rows->front(), now_ms);
    }
    Result<std::optional<Job>> job = SelectOne(conn, id);
    if (!job.ok()) return job.status();
    Result<Job> unchanged = UnchangedCancelResult(id, std::move(*job));
    if (!unchanged.ok()) return unchanged.status();
    out = std::move(*unchanged);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return out;
}

Status PostgresJobStore::DoDelete(const std::string& id) {
  return pool_->Transaction([&](PgConnection& conn) -> Status {
    Result<PgRows> deleted = conn.Query(
        "DELETE FROM jobs WHERE id = $1 AND status IN ('succeeded', 'failed', 'canceled')", id);
    if (!deleted.ok()) return deleted.status();
    if (deleted->affected() == 1) return Status::Ok();
    Result<PgRows> row = conn.Query("SELECT status FROM jobs WHERE id = $1", id);
    if (!row.ok()) return row.status();
    if (row->empty()) return Status::NotFound("no job " + id);
    return Status::FailedPrecondition("job " + id + " is " + row->Text(0, 0) +
                                      "; only finished jobs can be deleted");
  });
}

Result<std::int64_t> PostgresJobStore::DoRecoverExpired(std::int64_t now_ms, int max_attempts) {
  const std::string expired = " WHERE status = 'running' AND lease_expires_ms < $1";
  const std::string cleared =
      "lease_owner = '', lease_expires_ms = 0, version = version + 1, event_seq = event_seq + 1";
  struct Step {
    std::string sql;
    std::vector<PgParam> params;
  };
  const Step steps[] = {
      {SummarySql("UPDATE jobs SET status = 'canceled', error = $2, finished_at_ms = $1, " +
                  cleared + expired + " AND cancel_requested = 1 RETURNING "),
       {ToPgParam(now_ms), std::string(kCanceledOnRecovery)}},
      {SummarySql("UPDATE jobs SET status = 'failed', "
                  "error = 'abandoned after ' || attempts || $2::text, finished_at_ms = $1, " +
                  cleared + expired + " AND attempts >= $3 RETURNING "),
       {ToPgParam(now_ms), std::string(kAbandonedMessage), ToPgParam(max_attempts)}},
      {SummarySql("UPDATE jobs SET status = 'queued', placed = 0, started_at_ms = 0, " + cleared +
                  expired + " RETURNING "),
       {ToPgParam(now_ms)}},
  };
  std::int64_t total = 0;
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    total = 0;
    // One reaper at a time: another replica reaping now does this turn's work.
    Result<PgRows> mine =
        conn.Query("SELECT pg_try_advisory_xact_lock(hashtext(current_schema() || '.jp_reaper'))");
    if (!mine.ok()) return mine.status();
    if (mine->Text(0, 0) != "t") return Status::Ok();
    for (std::size_t i = 0; i < std::size(steps); ++i) {
      Result<PgRows> got = conn.QueryParams(steps[i].sql, steps[i].params);
      if (!got.ok()) return got.status();
      for (const Row& row : ToJobs(*got)) {
        if (Status st = LogStatus(conn, row, now_ms); !st.ok()) return st;
      }
      total += got->size();
      if (i + 1 == std::size(steps) && got->size() > 0) return NotifyQueued(conn, channel_);
    }
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return total;
}

Result<JobCounts> PostgresJobStore::DoCounts() {
  JobCounts counts;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    Result<PgRows> rows = conn.Query("SELECT status, COUNT(*) FROM jobs GROUP BY status");
    if (!rows.ok()) return rows.status();
    counts = {};
    for (int r = 0; r < rows->size(); ++r) {
      const std::int64_t n = rows->Int(r, 1);
      switch (ParseJobStatus(rows->Text(r, 0)).value_or(JobStatus::kFailed)) {
        case JobStatus::kQueued: counts.queued = n; break;
        case JobStatus::kRunning: counts.running = n; break;
        case JobStatus::kSucceeded: counts.succeeded = n; break;
        case JobStatus::kFailed: counts.failed = n; break;
        case JobStatus::kCanceled: counts.canceled = n; break;
      }
    }
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return counts;
}

Result<std::int64_t> PostgresJobStore::DoAppendEvents(const std::string& id,
                                                      const std::string& worker,
                                                      const std::vector<NewEvent>& events,
                                                      std::int64_t now_ms) {
  std::vector<std::string> types, payloads;
  for (const NewEvent& e : events) {
    types.push_back(e.type);
    payloads.push_back(e.payload);
  }
  const std::string type_array = PgTextArray(types), payload_array = PgTextArray(payloads);
  std::int64_t seq = 0;
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    Result<std::vector<Row>> rows = QueryJobs(
        conn, Sql("SELECT ", " FROM jobs WHERE id = $1 AND status = 'running' FOR UPDATE"), id);
    if (!rows.ok()) return rows.status();
    if (rows->empty() || rows->front().job.lease_owner != worker) {
      return ExplainMiss(conn, id, worker);
    }
    const Row& row = rows->front();
    const std::int64_t cap = MaxEventsPerJob(row.job.kind);
    const auto n = static_cast<std::int64_t>(events.size());
    if (row.job.event_seq + n > cap) {
      return Status::ResourceExhausted("job " + id + " would have more than " +
                                       std::to_string(cap) + " events, the most a " +
                                       JobKindName(row.job.kind) + " job may have");
    }
    // All of them in one statement: an execution appends hundreds at a time.
    Result<PgRows> inserted = conn.Query(
        "INSERT INTO job_events (job_seq, seq, type, payload, at) "
        "SELECT $1::bigint, $2::bigint + u.ord, u.type, u.payload, $5::bigint "
        "FROM unnest($3::text[], $4::text[]) WITH ORDINALITY AS u(type, payload, ord)",
        row.seq, row.job.event_seq, type_array, payload_array, now_ms);
    if (!inserted.ok()) return inserted.status();
    seq = row.job.event_seq + n;
    Result<PgRows> bumped =
        conn.Query("UPDATE jobs SET event_seq = $2 WHERE seq = $1", row.seq, seq);
    return bumped.ok() ? Status::Ok() : bumped.status();
  });
  if (!s.ok()) return s;
  return seq;
}

Result<std::vector<JobEvent>> PostgresJobStore::DoReadEvents(const std::string& id,
                                                             std::int64_t after_seq, int limit) {
  std::vector<JobEvent> events;
  bool exists = false;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    // One statement, one snapshot: "no events" and "no job" agree.
    Result<PgRows> rows = conn.Query(
        "SELECT e.seq, e.type, e.payload, e.at FROM jobs j LEFT JOIN LATERAL ("
        "SELECT seq, type, payload, at FROM job_events WHERE job_seq = j.seq AND seq > $2 "
        "ORDER BY seq LIMIT $3) e ON true WHERE j.id = $1 ORDER BY e.seq",
        id, after_seq, static_cast<std::int64_t>(limit));
    if (!rows.ok()) return rows.status();
    events.clear();
    exists = !rows->empty();
    for (int r = 0; r < rows->size(); ++r) {
      if (rows->IsNull(r, 0)) continue;  // the job without events after `after_seq`
      events.push_back({rows->Int(r, 0), rows->Text(r, 1), rows->Text(r, 2), rows->Int(r, 3)});
    }
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (!exists) return Status::NotFound("no job " + id);
  return events;
}

Result<std::optional<CallbackDelivery>> PostgresJobStore::DoClaimCallback(
    const std::string& deliverer, std::int64_t lease_ms, std::int64_t now_ms) {
  std::optional<CallbackDelivery> claimed;
  Status s = pool_->Run([&](PgConnection& conn) -> Status {
    claimed.reset();
    // One statement (atomic alone). SKIP LOCKED: a delivery another deliverer is claiming or
    // recording right now is passed over, never waited for, and never returned twice.
    Result<PgRows> rows = conn.Query(
        "UPDATE job_callbacks c SET due_ms = $2, claimed_by = $3 FROM jobs j "
        "WHERE c.job_seq = (SELECT job_seq FROM job_callbacks WHERE due_ms <= $1 "
        "ORDER BY due_ms, job_seq LIMIT 1 FOR UPDATE SKIP LOCKED) AND j.seq = c.job_seq "
        "RETURNING j.id, c.url, c.attempts, j.finished_at_ms",
        now_ms, now_ms + lease_ms, deliverer);
    if (!rows.ok()) return rows.status();
    if (rows->empty()) return Status::Ok();
    claimed = CallbackDelivery{rows->Text(0, 0), rows->Text(0, 1),
                               static_cast<int>(rows->Int(0, 2)), rows->Int(0, 3)};
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return claimed;
}

Result<std::int64_t> PostgresJobStore::DoRecordCallbackAttempt(
    const std::string& id, const std::string& deliverer, const std::string& payload,
    std::optional<std::int64_t> next_attempt_ms, std::int64_t now_ms) {
  std::int64_t seq = 0;
  Status s = pool_->Transaction([&](PgConnection& conn) -> Status {
    // The job row first, then its delivery: the order Finish (through the trigger) and Delete
    // (through the cascade) lock them in, so none of them deadlocks with another.
    Result<PgRows> job = conn.Query("SELECT seq, event_seq FROM jobs WHERE id = $1 FOR UPDATE", id);
    if (!job.ok()) return job.status();
    if (job->empty()) return Status::NotFound("no job " + id);
    const std::int64_t job_seq = job->Int(0, 0);
    Result<PgRows> held = conn.Query(
        "SELECT claimed_by, attempts FROM job_callbacks WHERE job_seq = $1 FOR UPDATE", job_seq);
    if (!held.ok()) return held.status();
    if (held->empty()) {
      return Status::FailedPrecondition("job " + id + " has no callback delivery pending");
    }
    if (held->Text(0, 0) != deliverer) {
      return Status::FailedPrecondition("the callback of job " + id + " is not claimed by " +
                                        deliverer);
    }
    // A "callback" event: event_seq moves, the job's version (its document) does not.
    seq = job->Int(0, 1) + 1;
    Result<PgRows> logged = conn.Query(
        "INSERT INTO job_events (job_seq, seq, type, payload, at) "
        "VALUES ($1, $2, 'callback', $3, $4)",
        job_seq, seq, payload, now_ms);
    if (!logged.ok()) return logged.status();
    Result<PgRows> bumped =
        conn.Query("UPDATE jobs SET event_seq = $2 WHERE seq = $1", job_seq, seq);
    if (!bumped.ok()) return bumped.status();
    // The delivery ends without a next attempt or at kMaxCallbackAttempts; otherwise it is
    // due again at next_attempt_ms, unclaimed.
    const bool again = next_attempt_ms && held->Int(0, 1) + 1 < kMaxCallbackAttempts;
    Result<PgRows> changed =
        again ? conn.Query(
                    "UPDATE job_callbacks SET attempts = attempts + 1, due_ms = $2, "
                    "claimed_by = '' WHERE job_seq = $1",
                    job_seq, *next_attempt_ms)
              : conn.Query("DELETE FROM job_callbacks WHERE job_seq = $1", job_seq);
    return changed.ok() ? Status::Ok() : changed.status();
  });
  if (!s.ok()) return s;
  return seq;
}

}  // namespace jp::service
