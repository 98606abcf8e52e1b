#include "service/serve/keys_command.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "service/cli/cli_common.h"
#include "service/common/log.h"
#include "service/http/auth.h"
#include "service/store/postgres_key_store.h"
#include "service/store/sqlite_key_store.h"

namespace jp::service {

Result<std::unique_ptr<KeyStore>> OpenKeyStore(const std::string& store, const std::string& db,
                                               Env& env) {
  auto as_interface = [](auto opened) -> Result<std::unique_ptr<KeyStore>> {
    if (!opened.ok()) return opened.status();
    return std::unique_ptr<KeyStore>(std::move(*opened));
  };
  if (store == "postgres") return as_interface(PostgresKeyStore::Open(db, env));
  return as_interface(SqliteKeyStore::Open(db, env));
}

namespace {

nlohmann::ordered_json KeyObject(const ApiKeyRecord& key) {
  nlohmann::ordered_json o = {{"id", key.id},
                              {"name", key.name},
                              {"scope", KeyScopeName(key.scope)},
                              {"created_at", FormatTimestampMs(key.created_at_ms)}};
  o["revoked_at"] = key.active() ? nlohmann::ordered_json(nullptr)
                                 : nlohmann::ordered_json(FormatTimestampMs(key.revoked_at_ms));
  return o;
}

int StoreFailure(const Status& status) {
  std::cerr << "error: " << status.message() << "\n";
  return cli::kExitFailure;
}

// Arguments are checked before this opens (and so creates) the database file.
Result<std::unique_ptr<KeyStore>> OpenKeys(const cli::Arguments& args) {
  auto db = args.values.find("--db");
  const std::string path = db == args.values.end() ? "./jampacker.db" : db->second;
  const bool postgres = path.rfind("postgresql://", 0) == 0 || path.rfind("postgres://", 0) == 0;
  return OpenKeyStore(postgres ? "postgres" : "sqlite", path, RealEnv());
}

int Create(const cli::Arguments& args) {
  auto name = args.values.find("--name");
  auto scope_name = args.values.find("--scope");
  if (name == args.values.end()) return cli::UsageError("keys create needs --name", KeysUsage());
  if (scope_name == args.values.end()) {
    return cli::UsageError("keys create needs --scope orders|admin", KeysUsage());
  }
  std::optional<KeyScope> scope = ParseKeyScope(scope_name->second);
  if (!scope) return cli::UsageError("--scope is orders or admin", KeysUsage());
  if (std::string problem = KeyNameProblem(name->second); !problem.empty()) {
    return cli::UsageError("--name: " + problem, KeysUsage());
  }
  if (!args.positional.empty()) {
    return cli::UsageError("unexpected argument '" + args.positional[0] + "'", KeysUsage());
  }
  Result<std::string> key = GenerateApiKey();
  if (!key.ok()) return StoreFailure(key.status());
  Result<std::unique_ptr<KeyStore>> keys = OpenKeys(args);
  if (!keys.ok()) return StoreFailure(keys.status());
  Result<ApiKeyRecord> made =
      (*keys)->Create(name->second, *scope, ApiKeyDigest(*key), RealEnv().NowMs());
  if (!made.ok()) {
    if (made.status().code() == StatusCode::kInternal ||
        made.status().code() == StatusCode::kUnavailable) {
      return StoreFailure(made.status());
    }
    std::cerr << "error: " << made.status().message() << "\n";
    return cli::kExitBadInput;
  }
  if (args.flags.count("--json")) {
    nlohmann::ordered_json o = KeyObject(*made);
    o["key"] = *key;
    std::cout << o.dump() << "\n";
  } else {
    // The key alone on stdout (KEY=$(jampacker keys create ...)); the rest is for the operator.
    std::cout << *key << "\n";
    std::cerr << "created key " << made->id << " (" << made->name << ", scope "
              << KeyScopeName(made->scope)
              << "). The key above is shown only now: only its SHA-256 is kept.\n";
  }
  return cli::kExitOk;
}

int List(const cli::Arguments& args) {
  if (!args.positional.empty()) {
    return cli::UsageError("unexpected argument '" + args.positional[0] + "'", KeysUsage());
  }
  Result<std::unique_ptr<KeyStore>> keys = OpenKeys(args);
  if (!keys.ok()) return StoreFailure(keys.status());
  Result<std::vector<ApiKeyRecord>> all = (*keys)->List();
  if (!all.ok()) return StoreFailure(all.status());
  if (args.flags.count("--json")) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const ApiKeyRecord& k : *all) list.push_back(KeyObject(k));
    std::cout << list.dump() << "\n";
    return cli::kExitOk;
  }
  for (const ApiKeyRecord& k : *all) {
    std::cout << k.id << "  " << KeyScopeName(k.scope) << (k.scope == KeyScope::kAdmin ? " " : "")
              << "  " << FormatTimestampMs(k.created_at_ms) << "  "
              << (k.active() ? "active " : "revoked") << "  " << k.name << "\n";
  }
  return cli::kExitOk;
}

// By id, or by the name of an active key.
int Revoke(const cli::Arguments& args) {
  if (args.positional.size() != 1) {
    return cli::UsageError("keys revoke takes one key id or name", KeysUsage());
  }
  const std::string& which = args.positional[0];
  Result<std::unique_ptr<KeyStore>> keys = OpenKeys(args);
  if (!keys.ok()) return StoreFailure(keys.status());
  Result<std::vector<ApiKeyRecord>> all = (*keys)->List();
  if (!all.ok()) return StoreFailure(all.status());
  std::string id;
  for (const ApiKeyRecord& k : *all) {
    if (k.id == which || (k.active() && k.name == which)) id = k.id;
  }
  if (id.empty()) {
    std::cerr << "error: no key with id or active name '" << which << "'\n";
    return cli::kExitBadInput;
  }
  Result<ApiKeyRecord> revoked = (*keys)->Revoke(id, RealEnv().NowMs());
  if (!revoked.ok()) return StoreFailure(revoked.status());
  std::cerr << "revoked key " << revoked->id << " (" << revoked->name << ")\n";
  return cli::kExitOk;
}

}  // namespace

const char* KeysUsage() {
  return R"(usage: jampacker keys create --name NAME --scope orders|admin [--db ./jampacker.db] [--json]
       jampacker keys list [--db ./jampacker.db] [--json]
       jampacker keys revoke ID|NAME [--db ./jampacker.db]

API keys for `jampacker serve --require-keys`, kept in the server's database (--db: the same
SQLite file as serve's, or its postgresql:// URL). `create` prints the new key (jpk_ + 64 hex digits) once on stdout: only
its SHA-256 is stored. Scope orders: the key's own jobs, sessions, cells and executions; admin:
everyone's, and /metrics. A name is 1 to 64 of [A-Za-z0-9._-], unique among active keys; at most
1000 keys are active. `revoke` ends a key at once, also for a running server.

Exit codes: 0 done, 1 the database failed, 2 bad arguments or no such key.
)";
}

int RunKeys(const std::vector<std::string>& args) {
  Result<cli::Arguments> parsed =
      cli::ParseArguments(args, {"--db", "--name", "--scope"}, {"--json"});
  if (!parsed.ok()) return cli::UsageError(parsed.status().message(), KeysUsage());
  if (parsed->help) {
    std::fputs(KeysUsage(), stdout);
    return cli::kExitOk;
  }
  if (parsed->positional.empty()) return cli::UsageError("which keys command?", KeysUsage());
  const std::string action = parsed->positional.front();
  parsed->positional.erase(parsed->positional.begin());
  if (action == "create") return Create(*parsed);
  if (action == "list") return List(*parsed);
  if (action == "revoke") return Revoke(*parsed);
  return cli::UsageError("unknown keys command '" + action + "'", KeysUsage());
}

}  // namespace jp::service
