// The one interface behind which API keys are kept (`serve --require-keys`). A key authenticates
// a caller and names a tenant: its id is the owner of every job, session and cell it creates. The
// store keeps only the SHA-256 of a key (the key itself is printed once, by `jampacker keys
// create`), with a name and a scope. Implementations: SqliteKeyStore (in the job database's
// file, so the CLI and the server share it) and MemoryKeyStore (the in-memory twin for tests).
// Thread-safe. Non-virtual interface, as JobStore: the public methods validate, Do* store.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/model/status.h"
#include "service/common/env.h"

namespace jp::service {

// orders: the caller's own jobs, sessions, cells and executions. admin: everyone's, and /metrics.
enum class KeyScope { kOrders, kAdmin };
const char* KeyScopeName(KeyScope scope);  // "orders", "admin"
std::optional<KeyScope> ParseKeyScope(const std::string& name);

// Key ids: "k" + 32 hex digits from the Env's secure random source. Not a secret: ids are
// listed and name owners; the key is what authenticates.
std::string NewKeyId(Env& env);

struct ApiKeyRecord {
  std::string id;
  std::string name;
  KeyScope scope = KeyScope::kOrders;
  std::string key_sha256;  // lower-case hex SHA-256 of the key
  std::int64_t created_at_ms = 0;
  std::int64_t revoked_at_ms = 0;  // 0: active
  bool active() const { return revoked_at_ms == 0; }
};

// Bounds every implementation enforces (README "Keys and tenants").
inline constexpr std::size_t kMaxKeyNameBytes = 64;  // 1..64 of [A-Za-z0-9._-]
inline constexpr std::int64_t kMaxActiveKeys = 1000;

class KeyStore {
 public:
  explicit KeyStore(Env& env) : env_(env) {}
  virtual ~KeyStore() = default;
  KeyStore(const KeyStore&) = delete;
  KeyStore& operator=(const KeyStore&) = delete;

  // Records a new active key, durably. kInvalidArgument for a bad name or digest;
  // kAlreadyExists when an active key has this name or the digest is known;
  // kResourceExhausted when kMaxActiveKeys keys are active.
  Result<ApiKeyRecord> Create(const std::string& name, KeyScope scope,
                              const std::string& key_sha256, std::int64_t now_ms);
  // The key whose SHA-256 is `key_sha256`, active or revoked (the caller checks); kNotFound.
  Result<ApiKeyRecord> FindByHash(const std::string& key_sha256);
  // Every key, revoked ones too, oldest first.
  Result<std::vector<ApiKeyRecord>> List();
  // Revokes key `id` for good (revoking a revoked key changes nothing); returns it. kNotFound.
  Result<ApiKeyRecord> Revoke(const std::string& id, std::int64_t now_ms);

 protected:
  Env& env() const { return env_; }

 private:
  virtual Result<ApiKeyRecord> DoCreate(const ApiKeyRecord& key) = 0;  // id and all fields set
  virtual Result<ApiKeyRecord> DoFindByHash(const std::string& key_sha256) = 0;
  virtual Result<std::vector<ApiKeyRecord>> DoList() = 0;
  virtual Result<ApiKeyRecord> DoRevoke(const std::string& id, std::int64_t now_ms) = 0;

  Env& env_;
};

// A key name's problem ("" when it is valid), shared by the store and the CLI's message.
std::string KeyNameProblem(const std::string& name);

}  // namespace jp::service
