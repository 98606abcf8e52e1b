#include "api/json_fields.h"

#include <cmath>

namespace jp::api {

using nlohmann::json;

json JsonNumber(double v) {
  // 2^53: beyond it not every integer is representable, so keep the double.
  if (std::isfinite(v) && v == std::trunc(v) && std::fabs(v) <= 9007199254740992.0) {
    return static_cast<std::int64_t>(v);
  }
  return v;
}

std::string FormatNumber(double v) { return JsonNumber(v).dump(); }

std::string Excerpt(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t end = max_bytes;
  // Back up over UTF-8 continuation bytes (10xxxxxx) so the cut never splits a character.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return std::string(text.substr(0, end)) + "... (" + std::to_string(text.size()) + " bytes)";
}

std::string PointerToken(std::string_view key) {
  std::string out;
  for (char c : Excerpt(key)) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

FieldReader::FieldReader(ValidationErrors* errors, int max_errors)
    : errors_(errors), max_errors_(max_errors) {}

void FieldReader::Fail(const std::string& pointer, std::string message) {
  if (count_++ < max_errors_) errors_->errors.push_back({pointer, std::move(message)});
}

void FieldReader::Finish() {
  if (count_ > max_errors_) {
    errors_->errors.push_back(
        {"", std::to_string(count_ - max_errors_) + " more errors not shown"});
  }
}

const json* FieldReader::Member(const json& object, std::string_view key, const std::string& at,
                                bool required) {
  auto it = object.find(key);
  if (it != object.end()) return &*it;
  if (required) Fail(at, "is required");
  return nullptr;
}

bool FieldReader::Object(const json& v, const std::string& at) {
  if (v.is_object()) return true;
  Fail(at, "must be an object");
  return false;
}

std::optional<std::string> FieldReader::String(const json& v, const std::string& at) {
  if (v.is_string()) return v.get<std::string>();
  Fail(at, "must be a string");
  return std::nullopt;
}

std::optional<std::string> FieldReader::Text(const json& v, const std::string& at,
                                             std::size_t max_bytes, bool non_empty) {
  const std::string limit = "a " + std::string(non_empty ? "non-empty " : "") +
                            "string of at most " + std::to_string(max_bytes) + " bytes";
  if (!v.is_string()) {
    Fail(at, "must be " + limit);
    return std::nullopt;
  }
  const std::string& s = v.get_ref<const std::string&>();
  if (s.size() > max_bytes) {
    Fail(at, "must be " + limit + " (this one has " + std::to_string(s.size()) + ")");
    return std::nullopt;
  }
  if (non_empty && s.empty()) {
    Fail(at, "must be " + limit);
    return std::nullopt;
  }
  for (char c : s) {
    auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      Fail(at, "must not contain control characters");
      return std::nullopt;
    }
  }
  return s;
}

std::optional<bool> FieldReader::Bool(const json& v, const std::string& at) {
  if (v.is_boolean()) return v.get<bool>();
  Fail(at, "must be true or false");
  return std::nullopt;
}

std::optional<double> FieldReader::Number(const json& v, const std::string& at) {
  if (v.is_number()) {
    double d = v.get<double>();
    if (std::isfinite(d)) return d;
    Fail(at, "must be a finite number");
    return std::nullopt;
  }
  Fail(at, "must be a number");
  return std::nullopt;
}

std::optional<double> FieldReader::NumberIn(const json& v, const std::string& at, double lo,
                                            double hi, const std::string& message) {
  if (v.is_number()) {
    double d = v.get<double>();
    if (d >= lo && d <= hi) return d;  // false for NaN
  }
  Fail(at, message);
  return std::nullopt;
}

std::optional<std::int64_t> FieldReader::Integer(const json& v, const std::string& at,
                                                 std::int64_t lo, std::int64_t hi,
                                                 const std::string& message) {
  if (v.is_number_integer()) {
    // Unsigned values above INT64_MAX are out of every range we use.
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
      Fail(at, message);
      return std::nullopt;
    }
    std::int64_t n = v.get<std::int64_t>();
    if (n >= lo && n <= hi) return n;
  } else if (v.is_number_float()) {
    double d = v.get<double>();
    if (d == std::trunc(d) && d >= static_cast<double>(lo) && d <= static_cast<double>(hi)) {
      return static_cast<std::int64_t>(d);
    }
  }
  Fail(at, message);
  return std::nullopt;
}

std::optional<std::string> FieldReader::OneOf(const json& v, const std::string& at,
                                              std::initializer_list<const char*> choices) {
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    for (const char* c : choices) {
      if (s == c) return s;
    }
  }
  std::string message = "must be one of ";
  bool first = true;
  for (const char* c : choices) {
    message += first ? "" : ", ";
    message += c;
    first = false;
  }
  Fail(at, std::move(message));
  return std::nullopt;
}

std::optional<std::array<double, 3>> FieldReader::Triple(const json& v, const std::string& at) {
  if (!v.is_array() || v.size() != 3) {
    Fail(at, "must be an array of 3 numbers");
    return std::nullopt;
  }
  std::array<double, 3> out{};
  bool ok = true;
  for (int a = 0; a < 3; ++a) {
    std::optional<double> d = Number(v[a], at + "/" + std::to_string(a));
    ok = ok && d.has_value();
    if (d) out[a] = *d;
  }
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace jp::api
