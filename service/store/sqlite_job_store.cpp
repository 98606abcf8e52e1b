#include "service/store/sqlite_job_store.h"

#include <limits>
#include <utility>
#include <vector>

#include "service/store/job_id.h"
#include "service/store/page_token.h"
#include "service/store/sqlite_job_callbacks.h"
#include "service/store/sqlite_job_rows.h"
#include "service/store/sqlite_job_schema.h"

namespace jp::service {

using sqlite_rows::Execute;
using sqlite_rows::kNoBind;
using sqlite_rows::QueryInt;
using sqlite_rows::QueryJobs;
using sqlite_rows::Row;
using sqlite_rows::Sql;

namespace {

constexpr char kAbandonedMessage[] =
    " attempts: the worker stopped (crash or shutdown) while running it";
constexpr char kCanceledOnRecovery[] = "canceled; its worker stopped before it could finish";
constexpr char kCanceledQueued[] = "canceled before it started";

}  // namespace

struct SqliteJobStore::PendingWrite {
  const WriteOp* op;
  bool done = false;
  Status status;
};

Result<std::unique_ptr<SqliteJobStore>> SqliteJobStore::Open(const std::string& path, Env& env) {
  Result<std::unique_ptr<SqliteConnection>> writer = SqliteConnection::Open(path);
  if (!writer.ok()) return writer.status();
  Status s = ConfigureJobConnection(**writer);
  if (s.ok()) s = MigrateJobSchema(**writer);
  if (s.ok()) s = MigrateCallbackSchema(**writer);
  if (!s.ok()) return s;
  Result<std::unique_ptr<SqliteConnection>> reader = SqliteConnection::Open(path);
  if (!reader.ok()) return reader.status();
  s = ConfigureJobConnection(**reader);
  if (!s.ok()) return s;
  return std::unique_ptr<SqliteJobStore>(
      new SqliteJobStore(env, std::move(writer).value(), std::move(reader).value()));
}

SqliteJobStore::~SqliteJobStore() = default;

std::int64_t SqliteJobStore::write_batches() const {
  std::lock_guard<std::mutex> lock(batch_mu_);
  return write_batches_;
}

Status SqliteJobStore::Write(const WriteOp& op) {
  PendingWrite request{&op, false, Status::Ok()};
  std::unique_lock<std::mutex> lock(batch_mu_);
  pending_.push_back(&request);
  // Leader/follower: whoever finds no commit in flight takes everything queued so far and
  // commits it; the others wait. While the leader fsyncs, new requests gather for the next batch.
  while (!request.done) {
    if (leader_active_) {
      batch_done_.wait(lock);
      continue;
    }
    leader_active_ = true;
    std::deque<PendingWrite*> batch;
    batch.swap(pending_);
    lock.unlock();
    CommitBatch(batch);
    lock.lock();
    ++write_batches_;
    leader_active_ = false;
    batch_done_.notify_all();
  }
  return request.status;
}

void SqliteJobStore::CommitBatch(const std::deque<PendingWrite*>& batch) {
  std::vector<Status> results(batch.size());
  Status s = writer_->Exec("BEGIN IMMEDIATE");
  BatchContext ctx;
  for (std::size_t i = 0; s.ok() && i < batch.size(); ++i) {
    // A savepoint per operation: one that fails part-way leaves no trace and spoils nothing else.
    s = writer_->Exec("SAVEPOINT op");
    if (!s.ok()) break;
    results[i] = (*batch[i]->op)(ctx);
    if (!results[i].ok()) {
      ctx.queued.reset();
      s = writer_->Exec("ROLLBACK TO op");
    }
    if (s.ok()) s = writer_->Exec("RELEASE op");
  }
  if (s.ok()) s = writer_->Exec("COMMIT");
  if (!s.ok() && !sqlite3_get_autocommit(writer_->db())) (void)writer_->Exec("ROLLBACK");
  // Results are published only now that the transaction is durable (or failed as a whole).
  std::lock_guard<std::mutex> lock(batch_mu_);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    batch[i]->status = s.ok() ? std::move(results[i]) : s;
    batch[i]->done = true;
  }
}

Status SqliteJobStore::InsertEvent(const std::string& id, std::int64_t seq, const std::string& type,
                                   const std::string& payload, std::int64_t now_ms) {
  Result<std::int64_t> inserted =
      Execute(*writer_,
              "INSERT INTO job_events (job_id, seq, type, payload, at) "
              "SELECT seq, ?2, ?3, ?4, ?5 FROM jobs WHERE id = ?1",
              [&](ScopedStatement& st) {
                st.Bind(1, id).Bind(2, seq).Bind(3, type).Bind(4, payload).Bind(5, now_ms);
              });
  return inserted.ok() ? Status::Ok() : inserted.status();
}

Status SqliteJobStore::LogEvent(Job& job, const std::string& type, const std::string& payload,
                                std::int64_t now_ms) {
  const std::int64_t seq = job.event_seq + 1;
  Result<std::int64_t> inserted =
      Execute(*writer_,
              "INSERT INTO job_events (job_id, seq, type, payload, at) "
              "SELECT seq, ?2, ?3, ?4, ?5 FROM jobs WHERE id = ?1",
              [&](ScopedStatement& st) {
                st.Bind(1, job.id).Bind(2, seq).Bind(3, type).Bind(4, payload).Bind(5, now_ms);
              });
  if (!inserted.ok()) return inserted.status();
  Result<std::int64_t> bumped =
      Execute(*writer_, "UPDATE jobs SET event_seq = ?2 WHERE id = ?1",
              [&](ScopedStatement& st) { st.Bind(1, job.id).Bind(2, seq); });
  if (!bumped.ok()) return bumped.status();
  job.event_seq = seq;
  return Status::Ok();
}

Result<CreateResult> SqliteJobStore::DoCreate(const NewJob& job, std::int64_t max_queued) {
  CreateResult out;
  Status s = Write([&](BatchContext& ctx) -> Status {
    Result<CreateResult> r = InsertOne(job, max_queued, ctx);
    if (!r.ok()) return r.status();
    out = std::move(r).value();
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return out;
}

Result<CreateResult> SqliteJobStore::InsertOne(const NewJob& job, std::int64_t max_queued,
                                               BatchContext& ctx) {
  if (!job.idempotency_key.empty()) {
    // The redundant "<> ''" lets SQLite use the partial unique index instead of a table scan.
    Result<std::vector<Row>> existing = QueryJobs(
        *writer_,
        Sql("SELECT ",
            " FROM jobs WHERE owner = ?2 AND idempotency_key = ?1 AND idempotency_key <> ''"),
        [&](ScopedStatement& s) { s.Bind(1, job.idempotency_key).Bind(2, job.owner); });
    if (!existing.ok()) return existing.status();
    if (!existing->empty()) {
      Job& found = existing->front().job;
      if (found.body_sha256 != job.body_sha256) {
        return Status::AlreadyExists("Idempotency-Key \"" + job.idempotency_key +
                                     "\" was already used with a different body (job " + found.id +
                                     ")");
      }
      return CreateResult{std::move(found), false};
    }
  }
  if (max_queued > 0) {
    if (!ctx.queued) {
      Result<std::int64_t> queued =
          QueryInt(*writer_, "SELECT COUNT(*) FROM jobs WHERE status = 'queued'", kNoBind);
      if (!queued.ok()) return queued.status();
      ctx.queued = *queued;
    }
    if (*ctx.queued >= max_queued) {
      return Status::ResourceExhausted("the queue is full (" + std::to_string(max_queued) +
                                       " jobs waiting)");
    }
  }
  Result<std::vector<Row>> inserted = QueryJobs(
      *writer_,
      Sql("INSERT INTO jobs (id, status, order_json, idempotency_key, body_sha256, total, "
          "created_at_ms, version, kind, order_id, planner, units, event_seq, owner) "
          "VALUES (?1, 'queued', ?2, ?3, ?4, ?5, ?6, 1, ?7, ?8, ?9, ?5, 1, ?10) RETURNING "),
      [&](ScopedStatement& s) {
        s.Bind(1, NewJobId(env())).Bind(2, job.order_json).Bind(3, job.idempotency_key);
        s.Bind(4, job.body_sha256).Bind(5, job.total).Bind(6, job.now_ms);
        s.Bind(7, std::string(JobKindName(job.kind))).Bind(8, job.order_id).Bind(9, job.planner);
        s.Bind(10, job.owner);
      });
  if (!inserted.ok()) return inserted.status();
  if (inserted->size() != 1) return Status::Internal("sqlite: insert returned no row");
  Job created = std::move(inserted->front().job);
  if (Status s = LogStatus(created, job.now_ms); !s.ok()) return s;
  if (!job.callback_url.empty()) {
    Result<std::int64_t> callback = Execute(
        *writer_, "INSERT INTO job_callbacks (job_id, url) VALUES (?1, ?2)",
        [&](ScopedStatement& st) { st.Bind(1, inserted->front().seq).Bind(2, job.callback_url); });
    if (!callback.ok()) return callback.status();
  }
  if (ctx.queued) ++*ctx.queued;
  return CreateResult{std::move(created), true};
}

Result<std::optional<Job>> SqliteJobStore::SelectOne(SqliteConnection& conn, const std::string& sql,
                                                     const std::string& key) {
  Result<std::vector<Row>> rows = QueryJobs(conn, sql, [&](ScopedStatement& s) { s.Bind(1, key); });
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return std::optional<Job>();
  return std::optional<Job>(std::move(rows->front().job));
}

Result<Job> SqliteJobStore::DoGet(const std::string& id) {
  std::lock_guard<std::mutex> lock(read_mu_);
  Result<std::optional<Job>> job =
      SelectOne(*reader_, Sql("SELECT ", " FROM jobs WHERE id = ?1"), id);
  if (!job.ok()) return job.status();
  if (!job->has_value()) return Status::NotFound("no job " + id);
  return std::move(**job);
}

Result<std::string> SqliteJobStore::DoOwnerOf(const std::string& id) {
  std::lock_guard<std::mutex> lock(read_mu_);
  Result<std::optional<std::string>> owner =
      sqlite_rows::QueryOptionalText(*reader_, "SELECT owner FROM jobs WHERE id = ?1",
                                     [&](ScopedStatement& st) { st.Bind(1, id); });
  if (!owner.ok()) return owner.status();
  if (!owner->has_value()) return Status::NotFound("no job " + id);
  return std::move(**owner);
}

Result<JobPage> SqliteJobStore::DoList(std::optional<JobStatus> status,
                                       const std::optional<std::string>& owner, int limit,
                                       std::optional<PageCursor> after) {
  std::vector<std::string> terms;
  if (status) terms.push_back(" status = ?1");
  if (owner) terms.push_back(" owner = ?5");  // jobs_owner_created serves it in keyset order
  if (after) terms.push_back(" (created_at_ms, seq) < (?2, ?3)");
  std::string where;
  for (const std::string& term : terms) where += (where.empty() ? " WHERE" : " AND") + term;
  std::string sql = sqlite_rows::SummarySql("SELECT ", " FROM jobs") + where +
                    " ORDER BY created_at_ms DESC, seq DESC LIMIT ?4";
  std::lock_guard<std::mutex> lock(read_mu_);
  Result<std::vector<Row>> rows = QueryJobs(*reader_, sql, [&](ScopedStatement& s) {
    if (status) s.Bind(1, std::string(JobStatusName(*status)));
    if (after) s.Bind(2, after->created_at_ms).Bind(3, after->seq);
    if (owner) s.Bind(5, *owner);
    s.Bind(4, static_cast<std::int64_t>(limit) + 1);  // one extra row tells whether more follow
  });
  if (!rows.ok()) return rows.status();
  JobPage page;
  if (static_cast<int>(rows->size()) > limit) {
    rows->resize(limit);
    page.next_page_token = EncodePageToken({rows->back().job.created_at_ms, rows->back().seq});
  }
  for (Row& r : *rows) page.jobs.push_back(std::move(r.job));
  return page;
}

Result<std::optional<Job>> SqliteJobStore::DoClaimNext(const std::string& worker,
                                                       std::int64_t lease_ms, std::int64_t now_ms) {
  std::optional<Job> claimed;
  Status s = Write([&](BatchContext& ctx) -> Status {
    Result<std::vector<Row>> rows = QueryJobs(
        *writer_,
        Sql("UPDATE jobs SET status = 'running', lease_owner = ?1, lease_expires_ms = ?2, "
            "attempts = attempts + 1, started_at_ms = ?3, "
            "version = version + 1, event_seq = event_seq + 1 "
            "WHERE seq = (SELECT seq FROM jobs WHERE status = 'queued' "
            "ORDER BY created_at_ms, seq LIMIT 1) RETURNING "),
        [&](ScopedStatement& st) {
          st.Bind(1, worker).Bind(2, now_ms + lease_ms).Bind(3, now_ms);
        });
    if (!rows.ok()) return rows.status();
    if (!rows->empty()) {
      Job job = std::move(rows->front().job);
      if (Status st = LogStatus(job, now_ms); !st.ok()) return st;
      claimed = std::move(job);
      if (ctx.queued) --*ctx.queued;
    }
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return claimed;
}

Status SqliteJobStore::ExplainMiss(const std::string& id, const std::string& worker) {
  Result<std::optional<Job>> job =
      SelectOne(*writer_, Sql("SELECT ", " FROM jobs WHERE id = ?1"), id);
  if (!job.ok()) return job.status();
  if (!job->has_value()) return Status::NotFound("no job " + id);
  const Job& j = **job;
  if (j.status != JobStatus::kRunning) {
    return Status::FailedPrecondition("job " + id + " is " + JobStatusName(j.status) +
                                      ", not running");
  }
  return Status::FailedPrecondition("job " + id + " is held by " + j.lease_owner + ", not " +
                                    worker);
}

Result<Job> SqliteJobStore::DoHeartbeat(const std::string& id, const std::string& worker,
                                        std::int64_t placed, std::int64_t total,
                                        std::int64_t lease_ms, std::int64_t now_ms) {
  Job out;
  Status s = Write([&](BatchContext&) -> Status {
    Result<std::int64_t> before = QueryInt(*writer_, "SELECT event_seq FROM jobs WHERE id = ?1",
                                           [&](ScopedStatement& st) { st.Bind(1, id); });
    Result<std::vector<Row>> rows = QueryJobs(
        *writer_,
        Sql("UPDATE jobs SET placed = ?3, total = ?4, lease_expires_ms = ?5, "
            "version = version + (placed <> ?3 OR total <> ?4), "
            "event_seq = event_seq + ((placed <> ?3 OR total <> ?4) AND event_seq < ?6) "
            "WHERE id = ?1 AND status = 'running' AND lease_owner = ?2 RETURNING "),
        [&](ScopedStatement& st) {
          st.Bind(1, id).Bind(2, worker).Bind(3, placed).Bind(4, total).Bind(5, now_ms + lease_ms);
          st.Bind(6, kMaxProgressEventSeq);
        });
    if (!rows.ok()) return rows.status();
    if (rows->empty()) return ExplainMiss(id, worker);
    out = std::move(rows->front().job);
    if (!before.ok()) return before.status();
    // The statement advanced event_seq exactly when the change earns an event.
    return out.event_seq != *before ? LogStatus(out, now_ms) : Status::Ok();
  });
  if (!s.ok()) return s;
  return out;
}

Status SqliteJobStore::DoFinish(const std::string& id, const std::string& worker, JobStatus status,
                                const std::string& result_json, const std::string& error,
                                std::int64_t now_ms) {
  return Write([&](BatchContext&) -> Status {
    // The summary columns only: the plan just written can be megabytes, and the event needs
    // none of it.
    Result<std::vector<Row>> changed = QueryJobs(
        *writer_,
        sqlite_rows::SummarySql(
            "UPDATE jobs SET status = ?3, result_json = ?4, error = ?5, finished_at_ms = ?6, "
            "lease_owner = '', lease_expires_ms = 0, "
            "version = version + 1, event_seq = event_seq + 1 "
            "WHERE id = ?1 AND status = 'running' AND lease_owner = ?2 RETURNING "),
        [&](ScopedStatement& st) {
          st.Bind(1, id).Bind(2, worker).Bind(3, std::string(JobStatusName(status)));
          st.Bind(4, status == JobStatus::kSucceeded ? result_json : std::string());
          st.Bind(5, status == JobStatus::kSucceeded ? std::string() : error).Bind(6, now_ms);
        });
    if (!changed.ok()) return changed.status();
    if (changed->size() != 1) return ExplainMiss(id, worker);
    return LogStatus(changed->front().job, now_ms);
  });
}

Status SqliteJobStore::DoRequeue(const std::string& id, const std::string& worker,
                                 std::int64_t now_ms) {
  return Write([&](BatchContext& ctx) -> Status {
    Result<std::vector<Row>> changed = QueryJobs(
        *writer_,
        sqlite_rows::SummarySql(
            "UPDATE jobs SET status = 'queued', lease_owner = '', "
            "lease_expires_ms = 0, placed = 0, started_at_ms = 0, attempts = MAX(attempts - 1, 0), "
            "version = version + 1, event_seq = event_seq + 1 "
            "WHERE id = ?1 AND status = 'running' AND lease_owner = ?2 "
            "RETURNING "),
        [&](ScopedStatement& st) { st.Bind(1, id).Bind(2, worker); });
    if (!changed.ok()) return changed.status();
    if (changed->size() != 1) return ExplainMiss(id, worker);
    if (Status st = LogStatus(changed->front().job, now_ms); !st.ok()) return st;
    if (ctx.queued) ++*ctx.queued;
    return Status::Ok();
  });
}

Result<Job> SqliteJobStore::DoRequestCancel(const std::string& id, std::int64_t now_ms) {
  Job out;
  Status s = Write([&](BatchContext& ctx) -> Status {
    Result<std::vector<Row>> rows =
        QueryJobs(*writer_,
                  Sql("UPDATE jobs SET status = 'canceled', error = ?2, finished_at_ms = ?3, "
                      "version = version + 1, event_seq = event_seq + 1 "
                      "WHERE id = ?1 AND status = 'queued' RETURNING "),
                  [&](ScopedStatement& st) {
                    st.Bind(1, id).Bind(2, std::string(kCanceledQueued)).Bind(3, now_ms);
                  });
    if (!rows.ok()) return rows.status();
    if (!rows->empty()) {
      if (ctx.queued) --*ctx.queued;
    } else {
      rows = QueryJobs(*writer_,
                       Sql("UPDATE jobs SET cancel_requested = 1, version = version + 1, "
                           "event_seq = event_seq + 1 WHERE id = ?1 "
                           "AND status = 'running' AND cancel_requested = 0 RETURNING "),
                       [&](ScopedStatement& st) { st.Bind(1, id); });
      if (!rows.ok()) return rows.status();
    }
    if (!rows->empty()) {
      out = std::move(rows->front().job);
      return LogStatus(out, now_ms);
    }
    Result<std::optional<Job>> job =
        SelectOne(*writer_, Sql("SELECT ", " FROM jobs WHERE id = ?1"), id);
    if (!job.ok()) return job.status();
    Result<Job> unchanged = UnchangedCancelResult(id, std::move(*job));
    if (!unchanged.ok()) return unchanged.status();
    out = std::move(*unchanged);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return out;
}

Status SqliteJobStore::DoDelete(const std::string& id) {
  return Write([&](BatchContext&) -> Status {
    Result<std::int64_t> events =
        Execute(*writer_,
                "DELETE FROM job_events WHERE job_id = (SELECT seq FROM jobs WHERE id = ?1 "
                "AND status IN ('succeeded', 'failed', 'canceled'))",
                [&](ScopedStatement& st) { st.Bind(1, id); });
    if (!events.ok()) return events.status();
    Result<std::int64_t> changed =
        Execute(*writer_,
                "DELETE FROM jobs WHERE id = ?1 AND status IN ('succeeded', 'failed', 'canceled')",
                [&](ScopedStatement& st) { st.Bind(1, id); });
    if (!changed.ok()) return changed.status();
    if (*changed == 1) return Status::Ok();
    Result<std::optional<Job>> job =
        SelectOne(*writer_, Sql("SELECT ", " FROM jobs WHERE id = ?1"), id);
    if (!job.ok()) return job.status();
    if (!job->has_value()) return Status::NotFound("no job " + id);
    return Status::FailedPrecondition("job " + id + " is " + JobStatusName((*job)->status) +
                                      "; only finished jobs can be deleted");
  });
}

Result<std::int64_t> SqliteJobStore::DoRecoverExpired(std::int64_t now_ms, int max_attempts) {
  const std::string expired = " WHERE status = 'running' AND lease_expires_ms < ?2";
  const std::string cleared =
      "lease_owner = '', lease_expires_ms = 0, version = version + 1, event_seq = event_seq + 1";
  const std::string statements[] = {
      sqlite_rows::SummarySql("UPDATE jobs SET status = 'canceled', error = ?3, "
                              "finished_at_ms = ?4, " +
                              cleared + expired + " AND cancel_requested = 1 RETURNING "),
      sqlite_rows::SummarySql(
          "UPDATE jobs SET status = 'failed', error = 'abandoned after ' || attempts || ?5, "
          "finished_at_ms = ?4, " +
          cleared + expired + " AND attempts >= ?6 RETURNING "),
      sqlite_rows::SummarySql("UPDATE jobs SET status = 'queued', placed = 0, started_at_ms = 0, " +
                              cleared + expired + " RETURNING "),
  };
  std::int64_t total = 0;
  Status s = Write([&](BatchContext& ctx) -> Status {
    ctx.queued.reset();
    total = 0;
    for (const std::string& sql : statements) {
      // Every statement gets all six values; SQLite ignores those it does not use (?1 is spare).
      Result<std::vector<Row>> changed = QueryJobs(*writer_, sql, [&](ScopedStatement& st) {
        st.Bind(1, std::int64_t{0}).Bind(2, now_ms);
        st.Bind(3, std::string(kCanceledOnRecovery)).Bind(4, now_ms);
        st.Bind(5, std::string(kAbandonedMessage)).Bind(6, static_cast<std::int64_t>(max_attempts));
      });
      if (!changed.ok()) return changed.status();
      for (Row& row : *changed) {
        if (Status st = LogStatus(row.job, now_ms); !st.ok()) return st;
      }
      total += static_cast<std::int64_t>(changed->size());
    }
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return total;
}

Result<JobCounts> SqliteJobStore::DoCounts() {
  std::lock_guard<std::mutex> lock(read_mu_);
  Result<sqlite3_stmt*> stmt =
      reader_->Prepare("SELECT status, COUNT(*) FROM jobs GROUP BY status");
  if (!stmt.ok()) return stmt.status();
  ScopedStatement s(*stmt);
  JobCounts counts;
  for (;;) {
    int rc = s.Step();
    if (rc == SQLITE_DONE) return counts;
    if (rc != SQLITE_ROW) return SqliteError(reader_->db(), rc, "count jobs");
    std::int64_t n = s.Int(1);
    switch (ParseJobStatus(s.Text(0)).value_or(JobStatus::kFailed)) {
      case JobStatus::kQueued: counts.queued = n; break;
      case JobStatus::kRunning: counts.running = n; break;
      case JobStatus::kSucceeded: counts.succeeded = n; break;
      case JobStatus::kFailed: counts.failed = n; break;
      case JobStatus::kCanceled: counts.canceled = n; break;
    }
  }
}

Result<std::int64_t> SqliteJobStore::DoAppendEvents(const std::string& id,
                                                    const std::string& worker,
                                                    const std::vector<NewEvent>& events,
                                                    std::int64_t now_ms) {
  std::int64_t seq = 0;
  Status s = Write([&](BatchContext&) -> Status {
    Result<std::optional<Job>> job =
        SelectOne(*writer_, Sql("SELECT ", " FROM jobs WHERE id = ?1 AND status = 'running'"), id);
    if (!job.ok()) return job.status();
    if (!job->has_value() || (*job)->lease_owner != worker) return ExplainMiss(id, worker);
    const std::int64_t cap = MaxEventsPerJob((*job)->kind);
    if ((*job)->event_seq + static_cast<std::int64_t>(events.size()) > cap) {
      return Status::ResourceExhausted("job " + id + " would have more than " +
                                       std::to_string(cap) + " events, the most a " +
                                       JobKindName((*job)->kind) + " job may have");
    }
    for (const NewEvent& e : events) {
      if (Status st = LogEvent(**job, e.type, e.payload, now_ms); !st.ok()) return st;
    }
    seq = (*job)->event_seq;
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return seq;
}

Result<std::vector<JobEvent>> SqliteJobStore::DoReadEvents(const std::string& id,
                                                           std::int64_t after_seq, int limit) {
  std::lock_guard<std::mutex> lock(read_mu_);
  // One read transaction for both statements, so "no events" and "no job" agree.
  if (Status s = reader_->Exec("BEGIN"); !s.ok()) return s;
  std::vector<JobEvent> events;
  Status status = Status::Ok();
  {
    Result<sqlite3_stmt*> stmt = reader_->Prepare(
        "SELECT e.seq, e.type, e.payload, e.at FROM job_events e JOIN jobs j ON e.job_id = j.seq "
        "WHERE j.id = ?1 AND e.seq > ?2 ORDER BY e.seq LIMIT ?3");
    if (!stmt.ok()) {
      status = stmt.status();
    } else {
      ScopedStatement st(*stmt);
      st.Bind(1, id).Bind(2, after_seq).Bind(3, static_cast<std::int64_t>(limit));
      for (;;) {
        int rc = st.Step();
        if (rc == SQLITE_DONE) break;
        if (rc != SQLITE_ROW) {
          status = SqliteError(reader_->db(), rc, "read events");
          break;
        }
        events.push_back({st.Int(0), st.Text(1), st.Text(2), st.Int(3)});
      }
    }
  }
  if (status.ok() && events.empty()) {
    Result<std::int64_t> exists = QueryInt(*reader_, "SELECT COUNT(*) FROM jobs WHERE id = ?1",
                                           [&](ScopedStatement& st) { st.Bind(1, id); });
    if (!exists.ok()) status = exists.status();
    else if (*exists == 0) status = Status::NotFound("no job " + id);
  }
  (void)reader_->Exec("COMMIT");
  if (!status.ok()) return status;
  return events;
}

Result<std::optional<CallbackDelivery>> SqliteJobStore::DoClaimCallback(
    const std::string& deliverer, std::int64_t lease_ms, std::int64_t now_ms) {
  constexpr char kDue[] =
      "SELECT job_id FROM job_callbacks WHERE due_ms <= ?1 ORDER BY due_ms LIMIT 1";
  {
    // Deliverers poll: nothing due costs one indexed read, not a write transaction.
    std::lock_guard<std::mutex> lock(read_mu_);
    Result<std::int64_t> due =
        QueryInt(*reader_, std::string("SELECT COUNT(*) FROM (") + kDue + ")",
                 [&](ScopedStatement& st) { st.Bind(1, now_ms); });
    if (!due.ok()) return due.status();
    if (*due == 0) return std::optional<CallbackDelivery>();
  }
  std::optional<CallbackDelivery> claimed;
  Status s = Write([&](BatchContext&) -> Status {
    claimed.reset();
    Result<sqlite3_stmt*> stmt = writer_->Prepare(
        std::string("UPDATE job_callbacks SET due_ms = ?2, claimed_by = ?3 WHERE job_id = (") +
        kDue +
        ") RETURNING url, attempts, (SELECT id FROM jobs WHERE seq = job_id), "
        "(SELECT finished_at_ms FROM jobs WHERE seq = job_id)");
    if (!stmt.ok()) return stmt.status();
    ScopedStatement st(*stmt);
    st.Bind(1, now_ms).Bind(2, now_ms + lease_ms).Bind(3, deliverer);
    int rc = st.Step();
    if (rc == SQLITE_ROW) {
      claimed = CallbackDelivery{st.Text(2), st.Text(0), static_cast<int>(st.Int(1)), st.Int(3)};
      rc = st.Step();
    }
    if (rc != SQLITE_DONE) return SqliteError(writer_->db(), rc, "claim a callback");
    return Status::Ok();
  });
  if (!s.ok()) return s;
  return claimed;
}

Result<std::int64_t> SqliteJobStore::DoRecordCallbackAttempt(
    const std::string& id, const std::string& deliverer, const std::string& payload,
    std::optional<std::int64_t> next_attempt_ms, std::int64_t now_ms) {
  std::int64_t seq = 0;
  Status s = Write([&](BatchContext&) -> Status {
    Result<std::vector<Row>> rows =
        QueryJobs(*writer_, sqlite_rows::SummarySql("SELECT ", " FROM jobs WHERE id = ?1"),
                  [&](ScopedStatement& st) { st.Bind(1, id); });
    if (!rows.ok()) return rows.status();
    if (rows->empty()) return Status::NotFound("no job " + id);
    Row& row = rows->front();
    // -1: no delivery pending; 0: claimed by another deliverer; 1: held by `deliverer`.
    Result<std::int64_t> held = QueryInt(
        *writer_,
        "SELECT COALESCE((SELECT claimed_by = ?2 FROM job_callbacks WHERE job_id = ?1), -1)",
        [&](ScopedStatement& st) { st.Bind(1, row.seq).Bind(2, deliverer); });
    if (!held.ok()) return held.status();
    if (*held < 0) {
      return Status::FailedPrecondition("job " + id + " has no callback delivery pending");
    }
    if (*held == 0) {
      return Status::FailedPrecondition("the callback of job " + id + " is not claimed by " +
                                        deliverer);
    }
    if (Status st = LogEvent(row.job, "callback", payload, now_ms); !st.ok()) return st;
    seq = row.job.event_seq;
    Result<std::int64_t> changed =
        next_attempt_ms
            ? Execute(*writer_,
                      "UPDATE job_callbacks SET attempts = attempts + 1, due_ms = ?2, "
                      "claimed_by = '' WHERE job_id = ?1",
                      [&](ScopedStatement& st) { st.Bind(1, row.seq).Bind(2, *next_attempt_ms); })
            : Result<std::int64_t>(std::int64_t{0});
    if (!changed.ok()) return changed.status();
    Result<std::int64_t> ended = Execute(
        *writer_, "DELETE FROM job_callbacks WHERE job_id = ?1 AND (?2 = 0 OR attempts >= ?3)",
        [&](ScopedStatement& st) {
          st.Bind(1, row.seq).Bind(2, std::int64_t{next_attempt_ms.has_value()});
          st.Bind(3, std::int64_t{kMaxCallbackAttempts});
        });
    return ended.ok() ? Status::Ok() : ended.status();
  });
  if (!s.ok()) return s;
  return seq;
}

}  // namespace jp::service
