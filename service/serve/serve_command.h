// `jampacker serve`: the HTTP service with its store and workers, until SIGTERM/SIGINT.
#pragma once

#include <string>
#include <vector>

#include "core/model/status.h"
#include "service/http/server_config.h"

namespace jp::service {

// argv[0] is the subcommand ("serve"); flags follow. Returns the process exit code:
// 0 after a clean shutdown or --help, 2 on a bad flag, 1 when the store or the port fails.
int RunServe(int argc, char** argv);

// Flags (without the subcommand) -> config. `--help` sets *help and returns the defaults.
Result<ServerConfig> ParseServeFlags(const std::vector<std::string>& args, bool* help);

const char* ServeUsage();

}  // namespace jp::service
