// `jampacker` entry point: a table of subcommands and nothing else. A new subcommand is one
// more row in kCommands (its usage line comes from the row).
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "service/cli/cli_check.h"
#include "service/cli/cli_common.h"
#include "service/cli/cli_execute.h"
#include "service/cli/cli_pack.h"
#include "service/cli/cli_render.h"
#include "service/cli/cli_score.h"
#include "service/common/allocator.h"
#include "service/serve/keys_command.h"
#include "service/serve/serve_command.h"

namespace {

// RunServe takes argv with the subcommand first.
int Serve(const std::vector<std::string>& args) {
  std::vector<std::string> owned = {"serve"};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  return jp::service::RunServe(static_cast<int>(owned.size()), argv.data());
}

constexpr jp::cli::Command kCommands[] = {
    {"pack", "pack an order and print the plan (verified by the checker)", jp::cli::RunPack},
    {"check", "verify a plan against its order", jp::cli::RunCheck},
    {"score", "the VMAC palletizing score of a pack list or plan", jp::cli::RunScore},
    {"execute", "run a plan on a simulated robot cell, events as NDJSON", jp::cli::RunExecute},
    {"render", "draw a bin of a plan as PNG or SVG (isometric)", jp::cli::RunRender},
    {"serve", "run the HTTP service (jampacker serve --help)", Serve},
    {"keys", "create, list and revoke API keys (serve --require-keys)", jp::service::RunKeys},
};

void PrintUsage(std::ostream& out) {
  out << "usage: jampacker <command> [args]   (jampacker <command> --help for details)\n"
         "       jampacker --help | --version\n\ncommands:\n";
  for (const jp::cli::Command& c : kCommands) {
    out << "  " << c.name << std::string(10 - std::string(c.name).size(), ' ') << c.summary << "\n";
  }
  out << "\nexit codes: 0 success, 1 internal failure, 2 bad input, 3 plan invalid (check)\n";
}

}  // namespace

int main(int argc, char** argv) {
  jp::service::KeepFreedMemoryForPlanning();  // before any thread (service/common/allocator.h)
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    PrintUsage(std::cerr);
    return jp::cli::kExitBadInput;
  }
  const std::string& name = args[0];
  if (name == "-h" || name == "--help") {
    PrintUsage(std::cout);
    return jp::cli::kExitOk;
  }
  if (name == "--version") {
    std::cout << "jampacker " << JAMPACKER_VERSION << "\n";
    return jp::cli::kExitOk;
  }
  for (const jp::cli::Command& c : kCommands) {
    if (name != c.name) continue;
    try {
      return c.run({args.begin() + 1, args.end()});
    } catch (const std::exception& e) {
      std::cerr << "error: internal: " << e.what() << "\n";
      return jp::cli::kExitFailure;
    }
  }
  std::cerr << "error: unknown command '" << name << "'\n\n";
  PrintUsage(std::cerr);
  return jp::cli::kExitBadInput;
}
