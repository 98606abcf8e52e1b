// The in-memory KeyStore: SqliteKeyStore's twin with identical semantics, for tests. Nothing
// survives the process (so `serve --require-keys` refuses `--store memory`: no key could exist).
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "service/store/key_store.h"

namespace jp::service {

class MemoryKeyStore final : public KeyStore {
 public:
  explicit MemoryKeyStore(Env& env = RealEnv()) : KeyStore(env) {}

 private:
  Result<ApiKeyRecord> DoCreate(const ApiKeyRecord& key) override;
  Result<ApiKeyRecord> DoFindByHash(const std::string& key_sha256) override;
  Result<std::vector<ApiKeyRecord>> DoList() override;
  Result<ApiKeyRecord> DoRevoke(const std::string& id, std::int64_t now_ms) override;

  std::mutex mu_;
  std::vector<ApiKeyRecord> keys_;  // oldest first; at most a few thousand
};

}  // namespace jp::service
