#include "service/store/memory_key_store.h"

#include <algorithm>

namespace jp::service {

Result<ApiKeyRecord> MemoryKeyStore::DoCreate(const ApiKeyRecord& key) {
  std::lock_guard<std::mutex> lock(mu_);
  std::int64_t active = 0;
  for (const ApiKeyRecord& k : keys_) {
    if (k.key_sha256 == key.key_sha256) return Status::AlreadyExists("this key is already known");
    if (!k.active()) continue;
    ++active;
    if (k.name == key.name) {
      return Status::AlreadyExists("an active key is already named '" + key.name + "'");
    }
  }
  if (active >= kMaxActiveKeys) {
    return Status::ResourceExhausted(std::to_string(kMaxActiveKeys) +
                                     " keys are active, the most there may be");
  }
  keys_.push_back(key);
  return key;
}

Result<ApiKeyRecord> MemoryKeyStore::DoFindByHash(const std::string& key_sha256) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = std::find_if(keys_.begin(), keys_.end(),
                         [&](const ApiKeyRecord& k) { return k.key_sha256 == key_sha256; });
  if (it == keys_.end()) return Status::NotFound("no such key");
  return *it;
}

Result<std::vector<ApiKeyRecord>> MemoryKeyStore::DoList() {
  std::lock_guard<std::mutex> lock(mu_);
  return keys_;
}

Result<ApiKeyRecord> MemoryKeyStore::DoRevoke(const std::string& id, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it =
      std::find_if(keys_.begin(), keys_.end(), [&](const ApiKeyRecord& k) { return k.id == id; });
  if (it == keys_.end()) return Status::NotFound("no key " + id);
  if (it->active()) it->revoked_at_ms = now_ms;
  return *it;
}

}  // namespace jp::service
