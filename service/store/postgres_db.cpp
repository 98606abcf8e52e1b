#include "service/store/postgres_db.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>

#include <libpq-fe.h>

namespace jp::service {

namespace {

// SQLSTATEs that a retry (or a later request) can get past.
bool Retryable(const std::string& sqlstate) {
  return sqlstate == "40001" || sqlstate == "40P01";  // serialization failure, deadlock
}

bool Unavailable(const std::string& sqlstate) {
  return sqlstate.rfind("08", 0) == 0  // connection exception
         || sqlstate == "53300"        // too many connections
         || sqlstate == "57P01" || sqlstate == "57P02" || sqlstate == "57P03"  // shutting down
         || sqlstate == "57014"                                                // statement timeout
         || sqlstate == "55P03"                                                // lock not available
         || Retryable(sqlstate);
}

std::string SqlState(const PGresult* res) {
  const char* state = res ? PQresultErrorField(res, PG_DIAG_SQLSTATE) : nullptr;
  return state ? state : "";
}

Status PgError(PGconn* conn, const PGresult* res, const std::string& what) {
  const std::string sqlstate = SqlState(res);
  std::string detail = res ? PQresultErrorMessage(res) : "";
  if (detail.empty() && conn) detail = PQerrorMessage(conn);
  while (!detail.empty() && (detail.back() == '\n' || detail.back() == ' ')) detail.pop_back();
  std::string message = "postgres: " + what + ": " + detail;
  if (!sqlstate.empty()) message += " [" + sqlstate + "]";
  // No SQLSTATE: libpq's own error (the connection broke), not the server's answer.
  if (sqlstate.empty() || (conn && PQstatus(conn) != CONNECTION_OK) || Unavailable(sqlstate)) {
    return Status::Unavailable(message);
  }
  if (sqlstate.rfind("22", 0) == 0) return Status::InvalidArgument(message);  // data exception
  return Status::Internal(message);
}

}  // namespace

std::int64_t PgRows::Int(int row, int col) const {
  const std::string& s = Text(row, col);
  std::int64_t v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

double PgRows::Double(int row, int col) const {
  return std::strtod(Text(row, col).c_str(), nullptr);
}

PgParam ToPgParam(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return std::string(buf);
}

std::string PgTextArray(const std::vector<std::string>& values) {
  std::string out = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ',';
    out += '"';
    for (char c : values[i]) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    out += '"';
  }
  return out + "}";
}

Result<std::unique_ptr<PgConnection>> PgConnection::Open(const std::string& url) {
  // The URL is expanded last, so its own settings override these defaults.
  const char* keys[] = {"connect_timeout", "application_name", "dbname", nullptr};
  const char* values[] = {"10", "jampacker", url.c_str(), nullptr};
  PGconn* conn = PQconnectdbParams(keys, values, 1);
  if (!conn) return Status::Unavailable("postgres: out of memory while connecting");
  if (PQstatus(conn) != CONNECTION_OK) {
    Status s = PgError(conn, nullptr, "connect");
    PQfinish(conn);
    return Status::Unavailable(s.message());
  }
  std::unique_ptr<PgConnection> out(new PgConnection(conn));
  // A bounded wait for every statement and lock, so a stuck server or a forgotten lock never
  // blocks a caller for good; UTC and UTF-8 whatever the server's defaults are; no NOTICEs
  // on stderr.
  Status s = out->Exec(
      "SET statement_timeout = 30000; SET idle_in_transaction_session_timeout = 60000; "
      "SET client_encoding = 'UTF8'; SET TIME ZONE 'UTC'; SET client_min_messages = warning");
  if (!s.ok()) return s;
  return out;
}

PgConnection::~PgConnection() { PQfinish(conn_); }

bool PgConnection::broken() const { return lost_ || PQstatus(conn_) != CONNECTION_OK; }

void PgConnection::NoteFailure(const PGresult* res) {
  const std::string sqlstate = SqlState(res);
  retryable_ = Retryable(sqlstate);
  // libpq reports a connection that broke mid-exchange without a SQLSTATE, sometimes before its
  // status says so: never reuse it.
  if (sqlstate.empty()) lost_ = true;
}

int PgConnection::socket() const { return PQsocket(conn_); }

std::string PgConnection::QuoteIdentifier(const std::string& name) const {
  char* quoted = PQescapeIdentifier(conn_, name.data(), name.size());
  if (!quoted) return "\"\"";
  std::string out(quoted);
  PQfreemem(quoted);
  return out;
}

Status PgConnection::Exec(const std::string& sql) {
  PGresult* res = PQexec(conn_, sql.c_str());
  ExecStatusType st = PQresultStatus(res);
  const bool ok = st == PGRES_COMMAND_OK || st == PGRES_TUPLES_OK;
  retryable_ = false;
  if (!ok) NoteFailure(res);
  Status s = ok ? Status::Ok() : PgError(conn_, res, sql);
  PQclear(res);
  return s;
}

Result<PgRows> PgConnection::QueryParams(const std::string& sql,
                                         const std::vector<PgParam>& params) {
  auto it = prepared_.find(sql);
  if (it == prepared_.end()) {
    std::string name = "jp" + std::to_string(prepared_.size());
    PGresult* res = PQprepare(conn_, name.c_str(), sql.c_str(), 0, nullptr);
    const bool ok = PQresultStatus(res) == PGRES_COMMAND_OK;
    if (!ok) NoteFailure(res);
    Status s = ok ? Status::Ok() : PgError(conn_, res, "prepare " + sql);
    PQclear(res);
    if (!s.ok()) return s;
    it = prepared_.emplace(sql, std::move(name)).first;
  }
  std::vector<const char*> values;
  values.reserve(params.size());
  for (const PgParam& p : params) {
    // Text parameters travel as C strings (and PostgreSQL text holds no NUL): refuse rather
    // than store a silently truncated value.
    if (p && p->find('\0') != std::string::npos) {
      return Status::InvalidArgument("postgres: a text value contains a NUL byte");
    }
    values.push_back(p ? p->c_str() : nullptr);
  }
  PGresult* res = PQexecPrepared(conn_, it->second.c_str(), static_cast<int>(values.size()),
                                 values.data(), nullptr, nullptr, 0);
  ExecStatusType st = PQresultStatus(res);
  retryable_ = false;
  if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
    NoteFailure(res);
    Status s = PgError(conn_, res, sql.substr(0, 80));
    PQclear(res);
    return s;
  }
  PgRows rows;
  rows.rows_ = PQntuples(res);
  rows.cols_ = PQnfields(res);
  const char* affected = PQcmdTuples(res);
  if (affected && *affected) rows.affected_ = std::strtoll(affected, nullptr, 10);
  rows.cells_.reserve(static_cast<std::size_t>(rows.rows_) * rows.cols_);
  rows.nulls_.reserve(rows.cells_.capacity());
  for (int r = 0; r < rows.rows_; ++r) {
    for (int c = 0; c < rows.cols_; ++c) {
      const bool null = PQgetisnull(res, r, c);
      rows.nulls_.push_back(null);
      rows.cells_.emplace_back(null ? "" : PQgetvalue(res, r, c),
                               null ? 0 : static_cast<std::size_t>(PQgetlength(res, r, c)));
    }
  }
  PQclear(res);
  return rows;
}

Result<int> PgConnection::DrainNotifications() {
  if (!PQconsumeInput(conn_)) return PgError(conn_, nullptr, "read notifications");
  int count = 0;
  while (PGnotify* n = PQnotifies(conn_)) {
    ++count;
    PQfreemem(n);
  }
  return count;
}

PgPool::PgPool(std::string url, int max_connections)
    : url_(std::move(url)), max_connections_(max_connections < 1 ? 1 : max_connections) {}

PgPool::~PgPool() = default;

Result<std::unique_ptr<PgConnection>> PgPool::Acquire() {
  {
    std::unique_lock<std::mutex> lock(mu_);
    freed_.wait(lock, [&] { return !idle_.empty() || open_ < max_connections_; });
    if (!idle_.empty()) {
      std::unique_ptr<PgConnection> conn = std::move(idle_.back());
      idle_.pop_back();
      return conn;
    }
    ++open_;  // reserve the slot while connecting outside the lock
  }
  Result<std::unique_ptr<PgConnection>> conn = PgConnection::Open(url_);
  if (!conn.ok()) {
    std::lock_guard<std::mutex> lock(mu_);
    --open_;
    freed_.notify_one();
  }
  return conn;
}

void PgPool::Release(std::unique_ptr<PgConnection> conn) {
  std::lock_guard<std::mutex> lock(mu_);
  if (conn && !conn->broken()) {
    idle_.push_back(std::move(conn));
    freed_.notify_one();
    return;
  }
  // A lost connection: the idle ones most likely went with it (a server restart, a failover),
  // so they are dropped too rather than failing one request each.
  open_ -= 1 + static_cast<int>(idle_.size());
  idle_.clear();
  freed_.notify_all();
}

Status PgPool::Run(const std::function<Status(PgConnection&)>& body) {
  Result<std::unique_ptr<PgConnection>> conn = Acquire();
  if (!conn.ok()) return conn.status();
  Status s = body(**conn);
  Release(std::move(*conn));
  return s;
}

Status PgPool::Transaction(const std::function<Status(PgConnection&)>& body) {
  Status s = Status::Ok();
  for (int run = 0; run < 3; ++run) {
    Result<std::unique_ptr<PgConnection>> acquired = Acquire();
    if (!acquired.ok()) return acquired.status();
    std::unique_ptr<PgConnection> conn = std::move(*acquired);
    s = conn->Exec("BEGIN");
    if (!s.ok() && conn->broken() && run == 0) {
      // A pooled connection the server dropped while it sat idle: nothing was sent yet, so a
      // fresh connection may safely try again.
      Release(std::move(conn));
      continue;
    }
    if (s.ok()) s = body(*conn);
    if (s.ok()) s = conn->Exec("COMMIT");
    if (!s.ok() && !conn->broken()) {
      const bool retryable = conn->last_error_retryable();
      (void)conn->Exec("ROLLBACK");
      conn->set_last_error_retryable(retryable);
    }
    const bool again = !s.ok() && !conn->broken() && conn->last_error_retryable();
    Release(std::move(conn));
    if (!again) return s;
  }
  return s;
}

PgListener::PgListener(std::string url, std::string channel, std::function<void()> on_notify)
    : url_(std::move(url)), channel_(std::move(channel)), on_notify_(std::move(on_notify)) {
  stop_fd_ = eventfd(0, EFD_CLOEXEC);
  thread_ = std::thread([this] { Run(); });
}

PgListener::~PgListener() {
  const std::uint64_t one = 1;
  if (stop_fd_ >= 0) (void)!write(stop_fd_, &one, sizeof one);
  thread_.join();
  if (stop_fd_ >= 0) close(stop_fd_);
}

void PgListener::Run() {
  // Waits for `fd` to be readable (or the stop signal) up to `timeout_ms`; false once stopped.
  auto wait = [this](int fd, int timeout_ms) {
    pollfd fds[2] = {{stop_fd_, POLLIN, 0}, {fd, POLLIN, 0}};
    int n = poll(fds, fd >= 0 ? 2 : 1, timeout_ms);
    return !(n > 0 && (fds[0].revents & POLLIN));
  };
  for (;;) {
    Result<std::unique_ptr<PgConnection>> conn = PgConnection::Open(url_);
    if (conn.ok() && !(*conn)->Exec("LISTEN " + (*conn)->QuoteIdentifier(channel_)).ok()) {
      conn = Status::Unavailable("LISTEN failed");
    }
    if (!conn.ok()) {
      if (!wait(-1, 1000)) return;  // the server is away: try again in a second
      continue;
    }
    on_notify_();  // whatever was sent while no connection listened
    for (;;) {
      if (!wait((*conn)->socket(), -1)) return;
      Result<int> got = (*conn)->DrainNotifications();
      if (!got.ok() || (*conn)->broken()) break;
      if (*got > 0) on_notify_();
    }
  }
}

Result<std::string> PgOwnerOf(PgPool& pool, const std::string& table, const std::string& what,
                              const std::string& id) {
  std::optional<std::string> owner;
  Status s = pool.Run([&](PgConnection& conn) -> Status {
    Result<PgRows> rows = conn.Query("SELECT owner FROM " + table + " WHERE id = $1", id);
    if (!rows.ok()) return rows.status();
    if (!rows->empty()) owner = rows->Text(0, 0);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (!owner) return Status::NotFound("no " + what + " " + id);
  return std::move(*owner);
}

Status PgMigrate(PgPool& pool, const std::string& component, const std::string& what, int latest,
                 const std::vector<const char*>& upgrades) {
  return pool.Transaction([&](PgConnection& conn) -> Status {
    // One migrating process at a time per schema (a transaction-scoped advisory lock): two
    // replicas starting together must not both create the tables.
    Result<PgRows> locked =
        conn.Query("SELECT pg_advisory_xact_lock(hashtext(current_schema() || '.jp_schema'))");
    if (!locked.ok()) return locked.status();
    Status s = conn.Exec(
        "CREATE TABLE IF NOT EXISTS schema_versions (component TEXT PRIMARY KEY, "
        "version INTEGER NOT NULL)");
    if (!s.ok()) return s;
    Result<PgRows> found =
        conn.Query("SELECT COALESCE((SELECT version FROM schema_versions WHERE component = $1), 0)",
                   component);
    if (!found.ok()) return found.status();
    const std::int64_t version = found->Int(0, 0);
    if (version > latest) {
      return Status::FailedPrecondition(what + " schema version " + std::to_string(version) +
                                        " is newer than this build supports (" +
                                        std::to_string(latest) + ")");
    }
    // Each step upgrades one version, in order, inside this one transaction.
    for (std::int64_t v = version; v < latest; ++v) {
      if (Status st = conn.Exec(upgrades[static_cast<std::size_t>(v)]); !st.ok()) return st;
    }
    if (version == latest) return Status::Ok();
    Result<PgRows> recorded = conn.Query(
        "INSERT INTO schema_versions (component, version) VALUES ($1, $2::integer) "
        "ON CONFLICT (component) DO UPDATE SET version = EXCLUDED.version",
        component, latest);
    return recorded.ok() ? Status::Ok() : recorded.status();
  });
}

}  // namespace jp::service
