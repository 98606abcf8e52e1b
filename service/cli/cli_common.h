// Shared pieces of the `jampacker` subcommands: the command table entry, exit codes, argument
// parsing, file I/O with "-" for the standard streams, and error printing by JSON pointer.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "api/order_json.h"
#include "core/model/status.h"

namespace jp::cli {

// Exit codes of every subcommand (README "Command line").
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // internal failure, nothing trustworthy was produced
inline constexpr int kExitBadInput = 2;  // unreadable or invalid input, bad arguments
inline constexpr int kExitPlanInvalid = 3;

// `jampacker <name> ARGS...`; `run` receives ARGS only.
struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

struct Arguments {
  std::vector<std::string> positional;        // "-" counts as positional (standard input/output)
  std::map<std::string, std::string> values;  // option -> value, for options that take one
  std::set<std::string> flags;                // flags given (options without a value)
  bool help = false;
};

// The one command-line parser of every subcommand (CLI11): `--opt VALUE`, `--opt=VALUE` (the last
// one given wins) for the options listed in `with_value`, the value-less `flags`, -h/--help, and
// `--` to end options. Unknown options and missing values are kInvalidArgument naming the option.
Result<Arguments> ParseArguments(const std::vector<std::string>& args,
                                 const std::vector<std::string>& with_value,
                                 const std::vector<std::string>& flags = {});

// The whole file, or standard input for "-". kInvalidArgument naming the path when unreadable.
Result<std::string> ReadInput(const std::string& path);
// Standard output for "-", otherwise the file (replaced); kInvalidArgument when not writable.
Status WriteOutput(const std::string& path, const std::string& text);

// How a path is named in messages ("-" is "<stdin>").
std::string DisplayName(const std::string& path);

// One "error: SOURCE: /pointer: message" line per error, on stderr.
void PrintErrors(const std::string& source, const api::ValidationErrors& errors);
// "error: MESSAGE" then the usage text, on stderr; returns kExitBadInput.
int UsageError(const std::string& message, const char* usage);

// The JSON order text of an order given as JSON or as a VMAC order.xml (recognised by content,
// api::LooksLikeXml, or forced by `vmac`); on failure prints why and returns nullopt.
std::optional<std::string> OrderJsonText(const std::string& text, const std::string& source,
                                         bool vmac = false);

// Reads and validates an order (JSON or VMAC order.xml); on failure prints why and returns
// nullopt (exit kExitBadInput).
std::optional<api::Order> LoadOrder(const std::string& path, bool vmac = false);

}  // namespace jp::cli
