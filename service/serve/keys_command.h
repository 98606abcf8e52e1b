// `jampacker keys create|list|revoke`: API keys for `serve --require-keys`, in the same database
// file as the server's (--db). Beside `serve` (not in cli/) because it opens the SQLite store.
#pragma once

#include <string>
#include <vector>

namespace jp::service {

// `args` without the subcommand. Returns the process exit code: 0 done (or --help), 2 bad
// arguments or an unknown key, 1 when the database fails.
int RunKeys(const std::vector<std::string>& args);

const char* KeysUsage();

}  // namespace jp::service
