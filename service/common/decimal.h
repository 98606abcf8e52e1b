// The one strict decimal parse of the service (flags, query parameters, headers), on
// std::from_chars: ASCII digits only (no sign, space or "0x"), the whole text, within [lo, hi].
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string_view>

namespace jp::service {

inline std::optional<std::int64_t> ParseDecimal(std::string_view text, std::int64_t lo,
                                                std::int64_t hi) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);  // unsigned: rejects '-'
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  if (value > static_cast<std::uint64_t>(INT64_MAX)) return std::nullopt;
  const auto v = static_cast<std::int64_t>(value);
  if (v < lo || v > hi) return std::nullopt;
  return v;
}

// Digits only, but any value above `cap` (however many digits) reads as `cap`.
inline std::optional<std::int64_t> ParseDecimalCapped(std::string_view text, std::int64_t cap) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ptr != end) return std::nullopt;
  if (ec == std::errc::result_out_of_range) return cap;
  if (ec != std::errc()) return std::nullopt;
  return value > static_cast<std::uint64_t>(cap) ? cap : static_cast<std::int64_t>(value);
}

}  // namespace jp::service
