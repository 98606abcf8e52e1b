// The one lower-case hex encoding of the service: digests, page tokens, ids.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace jp::service {

// Two lower-case digits per byte, in order.
std::string HexEncode(std::string_view bytes);
// `digits` (1..16) lower-case digits of the low bits of `value`, most significant first.
void AppendHex(std::uint64_t value, int digits, std::string* out);
// 1..16 lower-case hex digits (as written above) -> value; nullopt for anything else.
std::optional<std::uint64_t> ParseHex(std::string_view digits);

}  // namespace jp::service
