#include "service/store/page_token.h"

#include "service/common/hex.h"

namespace jp::service {

std::string EncodePageToken(const PageCursor& cursor) {
  std::string out;
  out.reserve(32);
  AppendHex(static_cast<std::uint64_t>(cursor.created_at_ms), 16, &out);
  AppendHex(static_cast<std::uint64_t>(cursor.seq), 16, &out);
  return out;
}

std::optional<PageCursor> DecodePageToken(const std::string& token) {
  if (token.size() != 32) return std::nullopt;
  auto created = ParseHex(std::string_view(token).substr(0, 16));
  auto seq = ParseHex(std::string_view(token).substr(16));
  constexpr std::uint64_t kSignBit = 1ULL << 63;
  if (!created || !seq || (*created & kSignBit) || (*seq & kSignBit)) return std::nullopt;
  return PageCursor{static_cast<std::int64_t>(*created), static_cast<std::int64_t>(*seq)};
}

}  // namespace jp::service
