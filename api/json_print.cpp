#include "api/json_print.h"

#include <algorithm>

namespace jp::api {

namespace {

using nlohmann::ordered_json;

constexpr int kIndent = 2;

bool Scalar(const ordered_json& v) { return !v.is_structured(); }

bool ScalarArray(const ordered_json& v) {
  return v.is_array() && std::all_of(v.begin(), v.end(), Scalar);
}

// One line: scalars and arrays of scalars, or containers of only those.
bool Inline(const ordered_json& v) {
  if (Scalar(v) || ScalarArray(v)) return true;
  return v.is_object() && std::all_of(v.begin(), v.end(), [](const ordered_json& m) {
           return Scalar(m) || ScalarArray(m);
         });
}

void Write(const ordered_json& v, int depth, std::string& out);

void WriteScalar(const ordered_json& v, std::string& out) {
  out += v.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

void WriteKey(const std::string& key, std::string& out) {
  WriteScalar(ordered_json(key), out);
  out += ": ";
}

void WriteInline(const ordered_json& v, std::string& out) {
  if (Scalar(v)) return WriteScalar(v, out);
  const bool object = v.is_object();
  out += object ? '{' : '[';
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ", ";
    first = false;
    if (object) WriteKey(it.key(), out);
    WriteInline(*it, out);
  }
  out += object ? '}' : ']';
}

void Write(const ordered_json& v, int depth, std::string& out) {
  if (Inline(v) || v.empty()) return WriteInline(v, out);
  const bool object = v.is_object();
  const std::string inner(static_cast<std::size_t>((depth + 1) * kIndent), ' ');
  out += object ? "{\n" : "[\n";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += inner;
    if (object) WriteKey(it.key(), out);
    Write(*it, depth + 1, out);
  }
  out += '\n';
  out.append(static_cast<std::size_t>(depth * kIndent), ' ');
  out += object ? '}' : ']';
}

}  // namespace

std::string PrettyJson(const ordered_json& value) {
  std::string out;
  Write(value, 0, out);
  return out;
}

}  // namespace jp::api
