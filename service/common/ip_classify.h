// What kind of IP address a callback would reach: the SSRF guard of callback_url (README
// "Callbacks"). Works on the 4 or 16 bytes of an address, so no socket library is needed.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/status.h"

namespace jp::service {

enum class AddressClass {
  kPublic,       // globally routable: the only class callbacks reach by default
  kUnspecified,  // 0.0.0.0, ::
  kLoopback,     // 127.0.0.0/8, ::1
  kPrivate,      // 10/8, 172.16/12, 192.168/16, 100.64/10 (shared CGN), fec0::/10 (site-local)
  kLinkLocal,    // 169.254/16, fe80::/10
  kUniqueLocal,  // fc00::/7
  kMulticast,    // 224/4, ff00::/8
  // Not globally reachable for another reason: 0/8, 192.0.0/24, documentation and benchmarking
  // ranges, 240/4 and broadcast, 2001:db8::/32, 100::/64 (discard), the IPv4-compatible ::/96.
  kReserved,
};

const char* AddressClassName(AddressClass c);  // "public", "loopback", "private", ...

// An IPv4 address, most significant byte first.
AddressClass ClassifyIpv4(const std::array<std::uint8_t, 4>& a);
// An IPv6 address. Those that carry an IPv4 address (IPv4-mapped ::ffff:0:0/96, NAT64
// 64:ff9b::/96, 6to4 2002::/16) are classified by it, so ::ffff:127.0.0.1 is loopback.
AddressClass ClassifyIpv6(const std::array<std::uint8_t, 16>& a);
// A textual address ("10.0.0.1", "::1", "::ffff:10.0.0.1"; no brackets, no zone id); nullopt
// when it is not an IP address literal.
std::optional<AddressClass> ClassifyIpLiteral(std::string_view text);

// Every address `host` (a name, or an IP literal without brackets) resolves to, as numeric text,
// once each is known to be public (or `allow_private`): the check callbacks make at POST and
// again before every delivery (a name may resolve elsewhere by then: DNS rebinding), connecting
// only to the addresses checked. kInvalidArgument naming the first address that is not public;
// kNotFound when the name does not resolve.
Result<std::vector<std::string>> ResolveCallbackHost(const std::string& host, bool allow_private);

}  // namespace jp::service
