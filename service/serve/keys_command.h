// `jampacker keys create|list|revoke`: API keys for `serve --require-keys`, in the same database
// as the server's (--db: a SQLite file, or a postgresql:// URL). Beside `serve` (not in cli/)
// because it opens the store.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/model/status.h"
#include "service/common/env.h"
#include "service/store/key_store.h"

namespace jp::service {

// `args` without the subcommand. Returns the process exit code: 0 done (or --help), 2 bad
// arguments or an unknown key, 1 when the database fails.
int RunKeys(const std::vector<std::string>& args);

const char* KeysUsage();

// The key store of `store` ("sqlite" or "postgres") at `db`, as serve and this command open it.
Result<std::unique_ptr<KeyStore>> OpenKeyStore(const std::string& store, const std::string& db,
                                               Env& env);

}  // namespace jp::service
