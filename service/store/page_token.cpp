#include "service/store/page_token.h"

namespace jp::service {

namespace {

constexpr char kHex[] = "0123456789abcdef";

void AppendHex64(std::uint64_t v, std::string* out) {
  for (int i = 15; i >= 0; --i) *out += kHex[(v >> (i * 4)) & 0xF];
}

std::optional<std::uint64_t> ParseHex64(const std::string& s, std::size_t pos) {
  std::uint64_t v = 0;
  for (std::size_t i = pos; i < pos + 16; ++i) {
    char c = s[i];
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else return std::nullopt;
    v = (v << 4) | static_cast<std::uint64_t>(d);
  }
  return v;
}

}  // namespace

std::string EncodePageToken(const PageCursor& cursor) {
  std::string out;
  out.reserve(32);
  AppendHex64(static_cast<std::uint64_t>(cursor.created_at_ms), &out);
  AppendHex64(static_cast<std::uint64_t>(cursor.seq), &out);
  return out;
}

std::optional<PageCursor> DecodePageToken(const std::string& token) {
  if (token.size() != 32) return std::nullopt;
  auto created = ParseHex64(token, 0);
  auto seq = ParseHex64(token, 16);
  constexpr std::uint64_t kSignBit = 1ULL << 63;
  if (!created || !seq || (*created & kSignBit) || (*seq & kSignBit)) return std::nullopt;
  return PageCursor{static_cast<std::int64_t>(*created), static_cast<std::int64_t>(*seq)};
}

}  // namespace jp::service
