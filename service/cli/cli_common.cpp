#include "service/cli/cli_common.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace jp::cli {

Result<Arguments> ParseArguments(const std::vector<std::string>& args,
                                 const std::vector<std::string>& with_value) {
  Arguments out;
  auto takes_value = [&](const std::string& name) {
    return std::find(with_value.begin(), with_value.end(), name) != with_value.end();
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") {
      out.positional.insert(out.positional.end(), args.begin() + i + 1, args.end());
      break;
    }
    if (a == "-h" || a == "--help") {
      out.help = true;
      continue;
    }
    if (a.size() < 2 || a[0] != '-') {
      out.positional.push_back(a);
      continue;
    }
    std::size_t eq = a.find('=');
    std::string name = a.substr(0, eq);
    if (!takes_value(name)) return Status::InvalidArgument("unknown option '" + name + "'");
    if (eq != std::string::npos) {
      out.values[name] = a.substr(eq + 1);
    } else if (i + 1 < args.size()) {
      out.values[name] = args[++i];
    } else {
      return Status::InvalidArgument("option '" + name + "' needs a value");
    }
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
  if (!out) return Status::InvalidArgument(path + ": cannot open for writing: " + std::strerror(errno));
  out << text;
  out.close();
  if (!out) return Status::InvalidArgument(path + ": cannot write: " + std::strerror(errno));
  return Status::Ok();
}

void PrintErrors(const std::string& source, const api::ValidationErrors& errors) {
  for (const api::FieldError& e : errors.errors) {
    std::cerr << "error: " << source << ": ";
    if (errors.syntax) std::cerr << "not valid JSON: ";
    if (!e.pointer.empty()) std::cerr << e.pointer << ": ";
    std::cerr << e.message << "\n";
  }
}

int UsageError(const std::string& message, const char* usage) {
  std::cerr << "error: " << message << "\n\n" << usage;
  return kExitBadInput;
}

std::optional<api::Order> LoadOrder(const std::string& path) {
  Result<std::string> text = ReadInput(path);
  if (!text.ok()) {
    std::cerr << "error: " << text.status().message() << "\n";
    return std::nullopt;
  }
  api::ValidationErrors errors;
  std::optional<api::Order> order = api::ParseOrder(*text, &errors);
  if (!order) PrintErrors(DisplayName(path), errors);
  return order;
}

}  // namespace jp::cli
