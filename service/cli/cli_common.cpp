#include "service/cli/cli_common.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "api/vmac_xml.h"

namespace jp::cli {

Result<Arguments> ParseArguments(const std::vector<std::string>& args,
                                 const std::vector<std::string>& with_value,
                                 const std::vector<std::string>& flags) {
  Arguments out;
  CLI::App app;
  app.set_help_flag("-h,--help");
  app.allow_extras();  // unknown options come back in remaining(), named in our own message
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  std::vector<std::string> values(with_value.size());
  std::vector<CLI::Option*> options;
  for (std::size_t i = 0; i < with_value.size(); ++i) {
    options.push_back(app.add_option(with_value[i], values[i])->allow_extra_args(false));
  }
  std::vector<CLI::Option*> flag_options;
  for (const std::string& flag : flags) flag_options.push_back(app.add_flag(flag));
  app.add_option("positional", out.positional);  // "-" is one: standard input/output
  try {
    // CLI11 reads "-o=x" as "-o" with the value "=x"; this parser always read it as "x".
    std::vector<std::string> split;
    bool options_ended = false;
    for (const std::string& arg : args) {
      options_ended = options_ended || arg == "--";
      const std::size_t eq = arg.find('=');
      const bool short_with_eq = !options_ended && arg.size() > 1 && arg[0] == '-' &&
                                 arg[1] != '-' && eq != std::string::npos;
      if (short_with_eq) {
        split.push_back(arg.substr(0, eq));
        split.push_back(arg.substr(eq + 1));
      } else {
        split.push_back(arg);
      }
    }
    std::vector<std::string> reversed(split.rbegin(), split.rend());  // CLI11 pops from the back
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out.help = true;
    return out;
  } catch (const CLI::ArgumentMismatch& e) {  // "-o: 1 required TEXT missing"
    const std::string what = e.what();
    return Status::InvalidArgument("option '" + what.substr(0, what.find(':')) + "' needs a value");
  } catch (const CLI::ParseError& e) {
    return Status::InvalidArgument(e.what());
  }
  for (const std::string& extra : app.remaining()) {
    if (extra == "--") continue;  // CLI11 keeps the end-of-options marker among the extras
    return Status::InvalidArgument("unknown option '" + extra.substr(0, extra.find('=')) + "'");
  }
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (options[i]->count() > 0) out.values[with_value[i]] = values[i];
  }
  for (std::size_t i = 0; i < flag_options.size(); ++i) {
    if (flag_options[i]->count() > 0) out.flags.insert(flags[i]);
  }
  return out;
}

std::string DisplayName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

Result<std::string> ReadInput(const std::string& path) {
  std::ostringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
    if (std::cin.bad()) return Status::InvalidArgument("<stdin>: cannot read standard input");
    return text.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument(path + ": cannot open: " + std::strerror(errno));
  text << in.rdbuf();
  if (in.bad()) return Status::InvalidArgument(path + ": cannot read: " + std::strerror(errno));
  return text.str();
}

Status WriteOutput(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) return Status::InvalidArgument("<stdout>: cannot write standard output");
    return Status::Ok();
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    return Status::InvalidArgument(path + ": cannot open for writing: " + std::strerror(errno));
  }
  out << text;
  out.close();
  if (!out) return Status::InvalidArgument(path + ": cannot write: " + std::strerror(errno));
  return Status::Ok();
}

void PrintErrors(const std::string& source, const api::ValidationErrors& errors) {
  for (const api::FieldError& e : errors.errors) {
    std::cerr << "error: " << source << ": ";
    // XML syntax errors say so themselves ("not well-formed XML ...").
    if (errors.syntax && e.message.rfind("not well-formed XML", 0) != 0) {
      std::cerr << "not valid JSON: ";
    }
    if (!e.pointer.empty()) std::cerr << e.pointer << ": ";
    std::cerr << e.message << "\n";
  }
}

int UsageError(const std::string& message, const char* usage) {
  std::cerr << "error: " << message << "\n\n" << usage;
  return kExitBadInput;
}

std::optional<std::string> OrderJsonText(const std::string& text, const std::string& source,
                                         bool vmac) {
  if (!vmac && !api::LooksLikeXml(text)) return text;
  api::ValidationErrors errors;
  std::optional<nlohmann::json> doc = api::VmacOrderToJson(text, &errors);
  if (!doc) {
    PrintErrors(source, errors);
    return std::nullopt;
  }
  return doc->dump();
}

std::optional<api::Order> LoadOrder(const std::string& path, bool vmac) {
  Result<std::string> raw = ReadInput(path);
  if (!raw.ok()) {
    std::cerr << "error: " << raw.status().message() << "\n";
    return std::nullopt;
  }
  std::optional<std::string> text = OrderJsonText(*raw, DisplayName(path), vmac);
  if (!text) return std::nullopt;
  api::ValidationErrors errors;
  std::optional<api::Order> order = api::ParseOrder(*text, &errors);
  if (!order) PrintErrors(DisplayName(path), errors);
  return order;
}

}  // namespace jp::cli
