// callback_url of an order: an absolute http(s) URL, parsed strictly so that what is validated
// at POST is exactly what the deliverer connects to (README "Callbacks"). Syntax only: whether
// the host may be reached (no private or loopback addresses) is the service's decision.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace jp::api {

inline constexpr std::size_t kMaxCallbackUrlBytes = 2048;

struct CallbackUrl {
  bool https = false;
  std::string host;  // lower case; an IPv6 literal without its brackets
  bool ip_literal = false;
  std::uint16_t port = 80;  // the scheme's default when none is given
  std::string target;       // path and query, "/" at least
};

// `http[s]://host[:port][/path][?query]`: the scheme in any case, a host name (letters, digits,
// '-' and '.', labels of 1 to 63 bytes, 253 in all), an IPv4 address or a bracketed IPv6
// address (no zone id), port 1..65535, path and query of RFC 3986 characters with valid
// %-escapes. Refused: other schemes, user info ("user@"), fragments, anything longer than
// kMaxCallbackUrlBytes. On failure `why` says what is wrong.
std::optional<CallbackUrl> ParseCallbackUrl(std::string_view text, std::string* why);

}  // namespace jp::api
