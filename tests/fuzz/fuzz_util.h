// Shared by the libFuzzer targets (one per file beside this): reading fixtures from the
// repository at start-up, and stopping on a broken invariant so libFuzzer keeps the input.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace jp::fuzz {

// A repository file (path relative to the source tree); aborts when missing: a fuzz target
// without its fixture would fuzz nothing.
inline std::string ReadSourceFile(const std::string& relative) {
  std::ifstream in(std::string(JP_SOURCE_DIR) + "/" + relative, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "fuzz: cannot read %s\n", relative.c_str());
    std::abort();
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A violated invariant: libFuzzer reports the abort as a crash and writes the input out.
[[noreturn]] inline void Fail(std::string_view what, std::string_view detail = {}) {
  std::fprintf(stderr, "fuzz invariant broken: %.*s %.*s\n", static_cast<int>(what.size()),
               what.data(), static_cast<int>(detail.size()), detail.data());
  std::abort();
}

}  // namespace jp::fuzz
