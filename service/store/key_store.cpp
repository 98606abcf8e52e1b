#include "service/store/key_store.h"

namespace jp::service {

const char* KeyScopeName(KeyScope scope) { return scope == KeyScope::kAdmin ? "admin" : "orders"; }

std::optional<KeyScope> ParseKeyScope(const std::string& name) {
  if (name == "orders") return KeyScope::kOrders;
  if (name == "admin") return KeyScope::kAdmin;
  return std::nullopt;
}

std::string NewKeyId(Env& env) { return "k" + RandomHex(env, 16); }

std::string KeyNameProblem(const std::string& name) {
  if (name.empty() || name.size() > kMaxKeyNameBytes) {
    return "a key name is 1 to " + std::to_string(kMaxKeyNameBytes) + " characters";
  }
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return "a key name is made of letters, digits, '.', '_' and '-'";
  }
  return "";
}

namespace {

bool IsSha256Hex(const std::string& s) {
  if (s.size() != 64) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

}  // namespace

Result<ApiKeyRecord> KeyStore::Create(const std::string& name, KeyScope scope,
                                      const std::string& key_sha256, std::int64_t now_ms) {
  if (std::string problem = KeyNameProblem(name); !problem.empty()) {
    return Status::InvalidArgument(problem);
  }
  if (!IsSha256Hex(key_sha256)) {
    return Status::InvalidArgument("a key digest is 64 lower-case hex digits");
  }
  ApiKeyRecord key;
  key.id = NewKeyId(env_);
  key.name = name;
  key.scope = scope;
  key.key_sha256 = key_sha256;
  key.created_at_ms = now_ms;
  return DoCreate(key);
}

Result<ApiKeyRecord> KeyStore::FindByHash(const std::string& key_sha256) {
  if (!IsSha256Hex(key_sha256)) return Status::NotFound("no such key");
  return DoFindByHash(key_sha256);
}

Result<std::vector<ApiKeyRecord>> KeyStore::List() { return DoList(); }

Result<ApiKeyRecord> KeyStore::Revoke(const std::string& id, std::int64_t now_ms) {
  if (id.empty()) return Status::NotFound("no key with an empty id");
  if (now_ms <= 0) return Status::InvalidArgument("a revocation needs its time (> 0)");
  return DoRevoke(id, now_ms);
}

}  // namespace jp::service
