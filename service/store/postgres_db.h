// A thin layer over libpq for the PostgreSQL stores: one connection with a cache of prepared
// statements, a bounded pool of them for any thread, the transaction helper every store method
// runs in, a LISTEN thread, and the versioned migration of a component's tables. libpq's own
// header stays in postgres_db.cpp: this one only names its connection type.
//
// Errors map to Status by SQLSTATE: a lost or refused connection, a deadlock or a serialization
// failure is kUnavailable (retryable: HTTP answers 503), bad data kInvalidArgument, the rest
// kInternal. The message names the operation and PostgreSQL's own explanation.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "core/model/status.h"

struct pg_conn;    // libpq's PGconn
struct pg_result;  // libpq's PGresult

namespace jp::service {

// A result, copied out of libpq in its text format (NULL reads as "").
class PgRows {
 public:
  int size() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  const std::string& Text(int row, int col) const { return cells_[Index(row, col)]; }
  std::int64_t Int(int row, int col) const;
  double Double(int row, int col) const;
  bool IsNull(int row, int col) const { return nulls_[Index(row, col)]; }
  std::int64_t affected() const { return affected_; }  // rows an INSERT/UPDATE/DELETE changed

 private:
  friend class PgConnection;
  std::size_t Index(int row, int col) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) +
           static_cast<std::size_t>(col);
  }
  int rows_ = 0, cols_ = 0;
  std::int64_t affected_ = 0;
  std::vector<std::string> cells_;
  std::vector<bool> nulls_;
};

using PgParam = std::optional<std::string>;  // nullopt: SQL NULL
inline PgParam ToPgParam(const std::string& v) { return v; }
inline PgParam ToPgParam(const char* v) { return std::string(v); }
inline PgParam ToPgParam(bool v) { return std::string(v ? "1" : "0"); }
PgParam ToPgParam(double v);  // exact (17 significant digits)
template <typename T>
requires std::is_integral_v<T> PgParam ToPgParam(T v) { return std::to_string(v); }

// A PostgreSQL array literal of text elements ({"a","b\"c"}), for `$n::text[]` parameters.
std::string PgTextArray(const std::vector<std::string>& values);

class PgConnection {
 public:
  // `url`: a libpq connection string or postgresql:// URI. Connects within 10 s (unless the URL
  // says otherwise) and bounds every statement to 30 s, so a dead server never hangs a caller.
  static Result<std::unique_ptr<PgConnection>> Open(const std::string& url);
  ~PgConnection();
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  // Statements without parameters (DDL, BEGIN, several separated by ';').
  Status Exec(const std::string& sql);
  // `sql` with $1.. bound to `args` (as text), prepared once per connection and cached.
  template <typename... Args>
  Result<PgRows> Query(const std::string& sql, const Args&... args) {
    return QueryParams(sql, {ToPgParam(args)...});
  }
  Result<PgRows> QueryParams(const std::string& sql, const std::vector<PgParam>& params);

  bool broken() const;  // the connection is lost: discard it
  // Whether the last failed statement was a deadlock or serialization failure (worth a rerun).
  bool last_error_retryable() const { return retryable_; }
  void set_last_error_retryable(bool retryable) { retryable_ = retryable; }
  std::string QuoteIdentifier(const std::string& name) const;
  // LISTEN support: the socket to wait on, and how many notifications arrived (consumed).
  int socket() const;
  Result<int> DrainNotifications();

 private:
  explicit PgConnection(pg_conn* conn) : conn_(conn) {}
  void NoteFailure(const pg_result* res);
  pg_conn* conn_;
  bool retryable_ = false;
  bool lost_ = false;  // an exchange broke: discard the connection
  std::unordered_map<std::string, std::string> prepared_;  // sql -> statement name
};

// Up to `max_connections` connections to one database, opened on demand and shared by every
// thread; a caller waits for a free one. A connection found lost is dropped with the idle ones.
class PgPool {
 public:
  PgPool(std::string url, int max_connections);
  ~PgPool();
  PgPool(const PgPool&) = delete;
  PgPool& operator=(const PgPool&) = delete;

  const std::string& url() const { return url_; }
  // Runs `body` inside BEGIN ... COMMIT (ROLLBACK when it fails). A deadlock or serialization
  // failure reruns it (up to 3 times in all), so `body` must set its outputs afresh each run. A
  // lost connection is discarded and kUnavailable returned (never retried: the commit may have
  // happened).
  Status Transaction(const std::function<Status(PgConnection&)>& body);
  // Runs `body` outside a transaction (one statement is atomic on its own).
  Status Run(const std::function<Status(PgConnection&)>& body);

 private:
  Result<std::unique_ptr<PgConnection>> Acquire();
  void Release(std::unique_ptr<PgConnection> conn);

  const std::string url_;
  const int max_connections_;
  std::mutex mu_;
  std::condition_variable freed_;
  std::vector<std::unique_ptr<PgConnection>> idle_;  // (mu_)
  int open_ = 0;                                     // idle + lent out (mu_)
};

// A thread that LISTENs on `channel` on a connection of its own and calls `on_notify` for every
// batch of notifications, and once after each reconnect (notifications sent while the
// connection was down are lost, so the caller must look for itself). Reconnects every second
// while the server is away. The destructor stops the thread; `on_notify` is not called after it.
class PgListener {
 public:
  PgListener(std::string url, std::string channel, std::function<void()> on_notify);
  ~PgListener();
  PgListener(const PgListener&) = delete;
  PgListener& operator=(const PgListener&) = delete;

 private:
  void Run();
  const std::string url_, channel_;
  const std::function<void()> on_notify_;
  int stop_fd_ = -1;  // an eventfd: written once to stop the thread
  std::thread thread_;
};

// The `owner` column of the row of `table` whose id is `id`; kNotFound ("no <what> <id>").
Result<std::string> PgOwnerOf(PgPool& pool, const std::string& table, const std::string& what,
                              const std::string& id);

// Brings `component`'s tables (its row in schema_versions) to `latest` in one transaction,
// serialised against other processes migrating the same database: `upgrades[v]` moves version
// v to v + 1. A database newer than `latest` is kFailedPrecondition, naming `what`.
Status PgMigrate(PgPool& pool, const std::string& component, const std::string& what, int latest,
                 const std::vector<const char*>& upgrades);

}  // namespace jp::service
