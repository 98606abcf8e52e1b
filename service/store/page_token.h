// The opaque List page token shared by every JobStore: the keyset (created_at_ms, seq) of the
// last job on the previous page, as exactly 32 lowercase hex digits. Anything else is rejected.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace jp::service {

struct PageCursor {
  std::int64_t created_at_ms = 0;
  std::int64_t seq = 0;  // insertion order, breaks ties between equal creation times
  auto operator<=>(const PageCursor&) const = default;
};

std::string EncodePageToken(const PageCursor& cursor);
// nullopt for a malformed token (wrong length, not lowercase hex, negative values).
std::optional<PageCursor> DecodePageToken(const std::string& token);

}  // namespace jp::service
