// Typed reads of JSON fields that record "pointer: message" errors instead of throwing, so one
// pass over a document reports every problem. Shared by the order and plan readers.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/order_json.h"

namespace jp::api {

// A number as JSON: an integer when the value is whole (so 1200.0 prints as 1200).
nlohmann::json JsonNumber(double v);
// The same, as text for messages ("1000000", "0.5").
std::string FormatNumber(double v);

// Input quoted in a message: at most `max_bytes` of it (cut at a UTF-8 character boundary),
// then "... (N bytes)", so a hostile document cannot make its error messages huge.
inline constexpr std::size_t kMaxEchoBytes = 64;
std::string Excerpt(std::string_view text, std::size_t max_bytes = kMaxEchoBytes);

// One reference token of a JSON pointer (RFC 6901: "~" -> "~0", "/" -> "~1"), shortened with
// Excerpt when longer than kMaxEchoBytes.
std::string PointerToken(std::string_view key);

class FieldReader {
 public:
  // Keeps at most `max_errors` errors; the rest are counted and summarised by Finish().
  FieldReader(ValidationErrors* errors, int max_errors);

  void Fail(const std::string& pointer, std::string message);
  bool failed() const { return count_ > 0; }
  // Appends the "N more errors" note when errors were dropped.
  void Finish();

  // The member `key` of `object` (pointer `at`), or nullptr when absent ("is required" if
  // required).
  const nlohmann::json* Member(const nlohmann::json& object, std::string_view key,
                               const std::string& at, bool required);
  // False (and an error) unless `v` is an object.
  bool Object(const nlohmann::json& v, const std::string& at);

  std::optional<std::string> String(const nlohmann::json& v, const std::string& at);
  // A string of at most `max_bytes` bytes without control characters (U+0000..U+001F, U+007F);
  // non-empty if `non_empty`. Messages state the limit, never the (possibly huge) value.
  std::optional<std::string> Text(const nlohmann::json& v, const std::string& at,
                                  std::size_t max_bytes, bool non_empty);
  std::optional<bool> Bool(const nlohmann::json& v, const std::string& at);
  // Any finite number.
  std::optional<double> Number(const nlohmann::json& v, const std::string& at);
  // A finite number in [lo, hi]; otherwise `message` (which should state the range).
  std::optional<double> NumberIn(const nlohmann::json& v, const std::string& at, double lo,
                                 double hi, const std::string& message);
  // A whole number (1 and 1.0 both count) in [lo, hi]; otherwise `message`.
  std::optional<std::int64_t> Integer(const nlohmann::json& v, const std::string& at,
                                      std::int64_t lo, std::int64_t hi, const std::string& message);
  // One of `choices`; otherwise "must be one of a, b, c".
  std::optional<std::string> OneOf(const nlohmann::json& v, const std::string& at,
                                   std::initializer_list<const char*> choices);
  // An array of exactly 3 finite numbers ("must be an array of 3 numbers" / ".../i: must be a
  // number").
  std::optional<std::array<double, 3>> Triple(const nlohmann::json& v, const std::string& at);

 private:
  ValidationErrors* errors_;
  int max_errors_;
  int count_ = 0;
};

}  // namespace jp::api
