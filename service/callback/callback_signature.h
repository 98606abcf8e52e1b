// The Jampacker-Signature header of a callback: `t=<unix seconds>,v1=<hex HMAC-SHA256(secret,
// t + "." + body)>`. Signing the timestamp with the body lets a receiver refuse replays of an
// old delivery (README "Callbacks" shows the receiver's check).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace jp::service {

// Lower-case hex HMAC-SHA256 of `data` under `key` (OpenSSL).
std::string HmacSha256Hex(std::string_view key, std::string_view data);

// The header's value for `body` sent at `unix_seconds`.
std::string CallbackSignature(std::string_view secret, std::int64_t unix_seconds,
                              std::string_view body);

}  // namespace jp::service
