#include "service/serve/serve_command.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "service/callback/callback_deliverer.h"
#include "service/callback/callback_secret.h"
#include "service/cli/cli_common.h"
#include "service/common/decimal.h"
#include "service/common/log.h"
#include "service/http/connection_limits.h"
#include "service/http/http_server.h"
#include "service/serve/keys_command.h"
#include "service/store/memory_cell_store.h"
#include "service/store/memory_job_store.h"
#include "service/store/memory_session_store.h"
#include "service/store/postgres_cell_store.h"
#include "service/store/postgres_job_store.h"
#include "service/store/postgres_session_store.h"
#include "service/store/sqlite_cell_store.h"
#include "service/store/sqlite_job_store.h"
#include "service/store/sqlite_session_store.h"
#include "service/worker/worker_pool.h"

namespace jp::service {
namespace {

bool ParseInt(const std::string& text, std::int64_t lo, std::int64_t hi, std::int64_t* out) {
  std::optional<std::int64_t> v = ParseDecimal(text, lo, hi);
  if (v) *out = *v;
  return v.has_value();
}

struct Flag {
  const char* name;
  std::function<bool(ServerConfig&, const std::string&)> set;  // false: bad value
  const char* expects;
};

template <typename T>
Flag IntFlag(const char* name, T ServerConfig::*field, std::int64_t lo, std::int64_t hi) {
  return {name,
          [=](ServerConfig& c, const std::string& v) {
            std::int64_t n = 0;
            if (!ParseInt(v, lo, hi, &n)) return false;
            c.*field = static_cast<T>(n);
            return true;
          },
          "an integer in range"};
}

const std::vector<Flag>& Flags() {
  constexpr std::int64_t kMaxInt = std::numeric_limits<int>::max();
  static const std::vector<Flag> flags = {
      {"--host",
       [](ServerConfig& c, const std::string& v) {
         c.host = v;
         return !v.empty();
       },
       "a host name or address"},
      IntFlag("--port", &ServerConfig::port, 0, 65535),
      {"--db",
       [](ServerConfig& c, const std::string& v) {
         c.db = v;
         return !v.empty();
       },
       "a file path (--store sqlite) or a postgresql:// URL (--store postgres)"},
      {"--store",
       [](ServerConfig& c, const std::string& v) {
         c.store = v;
         return v == "sqlite" || v == "memory" || v == "postgres";
       },
       "sqlite, postgres or memory"},
      {"--workers", IntFlag("--workers", &ServerConfig::workers, 1, 1024).set,
       "an integer from 1 to 1024 (leave the flag out for one per core)"},
      IntFlag("--io-threads", &ServerConfig::io_threads, 1, 256),
      IntFlag("--max-body-bytes", &ServerConfig::max_body_bytes, 1, std::int64_t{1} << 40),
      IntFlag("--max-units", &ServerConfig::max_units, 1, std::int64_t{1} << 40),
      IntFlag("--header-timeout-ms", &ServerConfig::header_timeout_ms, 1, kMaxInt),
      IntFlag("--read-timeout-ms", &ServerConfig::read_timeout_ms, 1, kMaxInt),
      IntFlag("--max-connections", &ServerConfig::max_connections, 1, kMaxInt),
      IntFlag("--max-connections-per-client", &ServerConfig::max_connections_per_client, 1,
              kMaxInt),
      IntFlag("--job-time-budget-ms", &ServerConfig::job_time_budget_ms, 1, kMaxInt),
      IntFlag("--max-queue", &ServerConfig::max_queue, 0, std::int64_t{1} << 40),
      IntFlag("--grace-ms", &ServerConfig::grace_ms, 0, kMaxInt),
      IntFlag("--sse-heartbeat-ms", &ServerConfig::sse_heartbeat_ms, 1, kMaxInt),
      IntFlag("--max-sessions", &ServerConfig::max_sessions, 1, 10'000),
      IntFlag("--rate-limit-rps", &ServerConfig::rate_limit_rps, 0, 1'000'000),
      IntFlag("--rate-limit-burst", &ServerConfig::rate_limit_burst, 1, 1'000'000),
      {"--callback-secret-file",
       [](ServerConfig& c, const std::string& v) {
         c.callback_secret_file = v;
         return !v.empty();
       },
       "a file path"},
      IntFlag("--callback-retry-initial-ms", &ServerConfig::callback_retry_initial_ms, 1,
              86'400'000),
      IntFlag("--callback-retry-window-ms", &ServerConfig::callback_retry_window_ms, 0,
              7 * 86'400'000LL),
      IntFlag("--callback-timeout-ms", &ServerConfig::callback_timeout_ms, 1, 600'000),
      IntFlag("--job-cache-bytes", &ServerConfig::job_cache_bytes, 0, std::int64_t{1} << 40),
      {"--io-nice",
       [](ServerConfig& c, const std::string& v) {
         std::int64_t magnitude = 0;  // a nice value is negative: "-" and 0..20
         if (v == "0") return (c.io_nice = 0, true);
         if (v.size() < 2 || v[0] != '-' || !ParseInt(v.substr(1), 1, 20, &magnitude)) return false;
         c.io_nice = -static_cast<int>(magnitude);
         return true;
       },
       "an integer from -20 to 0"},
  };
  return flags;
}

// Flags without a value.
constexpr char kAllowPrivateCallbacks[] = "--allow-private-callbacks";

// The callbacks' HMAC secret: the file given, or one beside the SQLite database (created at
// first start), or with --store memory or postgres a random one that lasts as long as the
// process.
Result<std::string> CallbackSecret(const ServerConfig& config, Env& env) {
  if (config.callback_secret_file.empty() && config.store == "memory") return RandomHex(env, 32);
  if (config.callback_secret_file.empty() && config.store == "postgres") {
    // No file beside a URL: every replica would sign with a key of its own.
    LogJson("warn", {{"msg",
                      "--store postgres without --callback-secret-file: callbacks are signed "
                      "with a random key of this process; give every replica the same file"}});
    return RandomHex(env, 32);
  }
  const std::string path = config.callback_secret_file.empty() ? config.db + ".callback-secret"
                                                               : config.callback_secret_file;
  return LoadOrCreateCallbackSecret(path, env);
}

// A concrete store's Open result as its interface.
template <typename Interface, typename Store>
Result<std::unique_ptr<Interface>> OpenAs(Result<std::unique_ptr<Store>> opened) {
  if (!opened.ok()) return opened.status();
  return std::unique_ptr<Interface>(std::move(*opened));
}

// Sessions live beside the jobs: in the same database file, or in memory with --store memory.
Result<std::unique_ptr<SessionStore>> OpenSessionStore(const ServerConfig& config, Env& env) {
  if (config.store == "memory") return std::unique_ptr<SessionStore>(new MemorySessionStore(env));
  if (config.store == "postgres")
    return OpenAs<SessionStore>(PostgresSessionStore::Open(config.db, env));
  auto store = SqliteSessionStore::Open(config.db, env);
  if (!store.ok()) return store.status();
  return std::unique_ptr<SessionStore>(std::move(*store));
}

// Robot cells, their offsets and live observations: beside the jobs, like the sessions.
Result<std::unique_ptr<CellStore>> OpenCellStore(const ServerConfig& config, Env& env) {
  if (config.store == "memory") return std::unique_ptr<CellStore>(new MemoryCellStore(env));
  if (config.store == "postgres") return OpenAs<CellStore>(PostgresCellStore::Open(config.db, env));
  auto store = SqliteCellStore::Open(config.db, env);
  if (!store.ok()) return store.status();
  return std::unique_ptr<CellStore>(std::move(*store));
}

Result<std::unique_ptr<JobStore>> OpenStore(const ServerConfig& config, Env& env) {
  if (config.store == "memory") return std::unique_ptr<JobStore>(new MemoryJobStore(env));
  // One connection per store thread, worker and callback deliverer, and the reaper's.
  if (config.store == "postgres") {
    return OpenAs<JobStore>(PostgresJobStore::Open(
        config.db, env, config.store_threads + config.workers + CallbackOptions().threads + 1));
  }
  auto store = SqliteJobStore::Open(config.db, env);
  if (!store.ok()) return store.status();
  return std::unique_ptr<JobStore>(std::move(*store));
}

}  // namespace

const char* ServeUsage() {
  return R"(usage: jampacker serve [flags]
  --host 127.0.0.1            address to listen on
  --port 8080                 0 picks a free port (logged on start-up)
  --db ./jampacker.db         SQLite job store (a file), or postgresql://... with --store postgres
  --store sqlite|postgres|memory
                              postgres: several replicas on one database (docs/stores.md);
                              memory: for tests only, jobs are lost on exit
  --workers <cores>           packing threads
  --io-threads 2              HTTP I/O threads
  --max-body-bytes 8388608    larger bodies get 413
  --max-units 200000          most units (sum of quantities) per order
  --header-timeout-ms 10000   time to send the request header (also keep-alive idle time)
  --read-timeout-ms 30000     time to send the body
  --max-connections 1024      connections beyond this get 503 and are closed at once
  --max-connections-per-client 128
                              the same, per client address (raise it behind a proxy)
  --job-time-budget-ms 60000  a job running longer fails
  --max-queue 10000           queued jobs beyond this get 503 (0: no limit)
  --grace-ms 10000            on SIGTERM/SIGINT, time for running jobs to finish
  --sse-heartbeat-ms 15000    keepalive comment interval of event streams
  --max-sessions 64           open live-cell sessions (POST /v1/sessions) beyond this get 503
  --require-keys              every /v1 route and /metrics needs an API key (jampacker keys)
  --rate-limit-rps 50         with keys: requests a second per key (0: no limit), beyond -> 429
  --rate-limit-burst 100      with keys: requests a key may make at once
  --allow-private-callbacks   callback_url may reach private, loopback and link-local addresses
  --callback-secret-file <db>.callback-secret
                              HMAC key of Jampacker-Signature (created when absent)
  --callback-retry-initial-ms 1000
                              first retry of a failed callback; doubles up to 5 min
  --callback-retry-window-ms 3600000
                              no callback attempt later than this after the job finished
  --callback-timeout-ms 10000 one callback attempt (connect, TLS, send, response)
  --job-cache-bytes 67108864  finished jobs' documents kept in memory for GET (0: none)
  --io-nice -10               nice of the HTTP I/O threads, -20..0 (below 0 needs CAP_SYS_NICE
                              or RLIMIT_NICE; without, they stay at 0)
)";
}

Result<ServerConfig> ParseServeFlags(const std::vector<std::string>& args, bool* help) {
  ServerConfig config;
  *help = false;
  std::vector<std::string> names;
  for (const Flag& f : Flags()) names.push_back(f.name);
  Result<cli::Arguments> parsed =
      cli::ParseArguments(args, names, {"--require-keys", kAllowPrivateCallbacks});
  if (!parsed.ok()) return parsed.status();
  if (parsed->help) {
    *help = true;
    return config;
  }
  if (!parsed->positional.empty()) {
    return Status::InvalidArgument("unexpected argument '" + parsed->positional[0] + "'");
  }
  config.require_keys = parsed->flags.count("--require-keys") > 0;
  config.allow_private_callbacks = parsed->flags.count(kAllowPrivateCallbacks) > 0;
  for (const Flag& flag : Flags()) {
    auto given = parsed->values.find(flag.name);
    if (given == parsed->values.end()) continue;
    const std::string& value = given->second;
    if (!flag.set(config, value)) {
      return Status::InvalidArgument("bad value '" + value + "' for " + flag.name + ": expected " +
                                     flag.expects);
    }
  }
  if (config.require_keys && config.store == "memory") {
    return Status::InvalidArgument(
        "--require-keys needs --store sqlite: keys are made in the database file by "
        "`jampacker keys create --db`");
  }
  return config;
}

int RunServe(int argc, char** argv) {
  std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  bool help = false;
  Result<ServerConfig> parsed = ParseServeFlags(args, &help);
  if (help) {
    std::fputs(ServeUsage(), stdout);
    return 0;
  }
  if (!parsed.ok()) {
    std::fprintf(stderr, "jampacker serve: %s\n%s", parsed.status().message().c_str(),
                 ServeUsage());
    return 2;
  }
  ServerConfig config = std::move(*parsed);
  if (config.workers <= 0) config.workers = std::max(1u, std::thread::hardware_concurrency());

  Env& env = RealEnv();
  Result<std::unique_ptr<JobStore>> store = OpenStore(config, env);
  if (!store.ok()) {
    LogJson("error", {{"msg", "cannot open the job store"}, {"error", store.status().message()}});
    return 1;
  }
  // Jobs whose lease expired (their worker crashed) go back to the queue, or fail after 3
  // attempts. Only expired ones: a live lease may be another replica's, on the same store. A
  // job this process ran before a crash is recovered by the reaper once its lease runs out.
  Result<std::int64_t> recovered = (*store)->RecoverExpired(env.NowMs(), 3);
  if (!recovered.ok()) {
    LogJson("error", {{"msg", "recovery failed"}, {"error", recovered.status().message()}});
    return 1;
  }
  if (*recovered > 0) LogJson("info", {{"msg", "recovered jobs"}, {"count", *recovered}});

  Result<std::unique_ptr<CellStore>> cells = OpenCellStore(config, env);
  if (!cells.ok()) {
    LogJson("error", {{"msg", "cannot open the cell store"}, {"error", cells.status().message()}});
    return 1;
  }

  WorkerPoolOptions options;
  options.cells = cells->get();
  options.workers = config.workers;
  options.job_time_budget = std::chrono::milliseconds(config.job_time_budget_ms);
  options.max_units = config.max_units;
  // Jobs queued on any replica wake the workers (LISTEN/NOTIFY): the poll is only a fallback.
  if (config.store == "postgres") options.poll_interval = std::chrono::milliseconds(1000);
  WorkerPool workers(**store, options, env);
  workers.Start();

  Result<std::string> secret = CallbackSecret(config, env);
  if (!secret.ok()) {
    LogJson("error",
            {{"msg", "cannot load the callback secret"}, {"error", secret.status().message()}});
    workers.Stop(std::chrono::milliseconds(0));
    return 1;
  }
  CallbackOptions callback_options;
  callback_options.secret = std::move(*secret);
  callback_options.retry.initial_ms = config.callback_retry_initial_ms;
  callback_options.retry.window_ms = config.callback_retry_window_ms;
  callback_options.timeout = std::chrono::milliseconds(config.callback_timeout_ms);
  callback_options.allow_private = config.allow_private_callbacks;
  CallbackDeliverer callbacks(**store, std::move(callback_options), env);
  callbacks.Start();

  // Every connection is a descriptor: take all the process may have (accept failing with EMFILE
  // is still handled, by refusing).
  std::int64_t fd_limit = RaiseFileLimit();
  Result<std::unique_ptr<SessionStore>> sessions = OpenSessionStore(config, env);
  if (!sessions.ok()) {
    LogJson("error",
            {{"msg", "cannot open the session store"}, {"error", sessions.status().message()}});
    workers.Stop(std::chrono::milliseconds(0));
    return 1;
  }
  // API keys live in the database file the CLI writes (`jampacker keys create --db`).
  std::unique_ptr<KeyStore> keys;
  if (config.require_keys) {
    auto opened = OpenKeyStore(config.store, config.db, env);
    if (!opened.ok()) {
      LogJson("error",
              {{"msg", "cannot open the key store"}, {"error", opened.status().message()}});
      workers.Stop(std::chrono::milliseconds(0));
      return 1;
    }
    keys = std::move(*opened);
    Result<std::vector<ApiKeyRecord>> known = keys->List();
    if (known.ok() && std::none_of(known->begin(), known->end(),
                                   [](const ApiKeyRecord& k) { return k.active(); })) {
      LogJson("warn", {{"msg",
                        "no active API key: every /v1 request is refused until "
                        "`jampacker keys create --db` makes one"},
                       {"db", config.db}});
    }
  } else if (config.host != "127.0.0.1" && config.host != "::1" && config.host != "localhost") {
    LogJson("warn", {{"msg",
                      "serving without API keys beyond loopback: anyone reaching the port "
                      "sees every job (serve --require-keys)"},
                     {"host", config.host}});
  }
  HttpServer server(config, **store, **sessions, &workers, env);
  server.UseCells(**cells);
  if (keys) server.UseKeys(*keys);
  Status started = server.Start();
  if (!started.ok()) {
    LogJson("error", {{"msg", "cannot start the server"}, {"error", started.message()}});
    workers.Stop(std::chrono::milliseconds(0));
    return 1;
  }
  LogJson("info", {{"msg", "listening"},
                   {"host", config.host},
                   {"port", server.port()},
                   {"workers", config.workers},
                   {"store", config.store},
                   {"require_keys", config.require_keys},
                   {"fd_limit", fd_limit}});

  server.WaitForSignal();
  LogJson("info", {{"msg", "shutting down"}, {"grace_ms", config.grace_ms}});
  auto start = std::chrono::steady_clock::now();
  std::chrono::milliseconds grace(config.grace_ms);
  server.Stop(grace);
  auto spent = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - start);
  workers.Stop(std::max(std::chrono::milliseconds(0), grace - spent));
  callbacks.Stop();  // an attempt cut short is made again after the restart
  store->reset();
  LogJson("info", {{"msg", "stopped"}});
  return 0;
}

}  // namespace jp::service
