#include "service/common/ip_classify.h"

#include <algorithm>
#include <cstring>
#include <string>

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

namespace jp::service {

const char* AddressClassName(AddressClass c) {
  switch (c) {
    case AddressClass::kPublic: return "public";
    case AddressClass::kUnspecified: return "unspecified";
    case AddressClass::kLoopback: return "loopback";
    case AddressClass::kPrivate: return "private";
    case AddressClass::kLinkLocal: return "link-local";
    case AddressClass::kUniqueLocal: return "unique-local";
    case AddressClass::kMulticast: return "multicast";
    case AddressClass::kReserved: return "reserved";
  }
  return "reserved";
}

AddressClass ClassifyIpv4(const std::array<std::uint8_t, 4>& a) {
  const std::uint32_t v = (std::uint32_t{a[0]} << 24) | (std::uint32_t{a[1]} << 16) |
                          (std::uint32_t{a[2]} << 8) | std::uint32_t{a[3]};
  // Whether v lies in prefix/bits.
  auto in = [v](std::uint32_t prefix, int bits) {
    const std::uint32_t mask = bits == 0 ? 0 : ~std::uint32_t{0} << (32 - bits);
    return (v & mask) == prefix;
  };
  if (v == 0) return AddressClass::kUnspecified;
  if (in(0x7f000000, 8)) return AddressClass::kLoopback;
  if (in(0x0a000000, 8) || in(0xac100000, 12) || in(0xc0a80000, 16) || in(0x64400000, 10)) {
    return AddressClass::kPrivate;
  }
  if (in(0xa9fe0000, 16)) return AddressClass::kLinkLocal;
  if (in(0xe0000000, 4)) return AddressClass::kMulticast;
  if (in(0x00000000, 8) || in(0xc0000000, 24) || in(0xc0000200, 24) || in(0xc6120000, 15) ||
      in(0xc6336400, 24) || in(0xcb007100, 24) || in(0xf0000000, 4)) {
    return AddressClass::kReserved;  // 240/4 includes the broadcast address
  }
  return AddressClass::kPublic;
}

AddressClass ClassifyIpv6(const std::array<std::uint8_t, 16>& a) {
  // Whether the first `n` bytes are `bytes`.
  auto starts = [&a](std::initializer_list<std::uint8_t> bytes) {
    std::size_t i = 0;
    for (std::uint8_t b : bytes) {
      if (a[i++] != b) return false;
    }
    return true;
  };
  auto embedded = [&a](std::size_t at) {
    return ClassifyIpv4({a[at], a[at + 1], a[at + 2], a[at + 3]});
  };
  bool zero_prefix = true;  // the first 12 bytes are zero
  for (std::size_t i = 0; i < 12; ++i) zero_prefix = zero_prefix && a[i] == 0;
  if (zero_prefix) {
    if (a[12] == 0 && a[13] == 0 && a[14] == 0 && a[15] == 0) return AddressClass::kUnspecified;
    if (a[12] == 0 && a[13] == 0 && a[14] == 0 && a[15] == 1) return AddressClass::kLoopback;
    return AddressClass::kReserved;  // IPv4-compatible (deprecated): never a callback target
  }
  if (starts({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xff, 0xff})) return embedded(12);     // IPv4-mapped
  if (starts({0, 0x64, 0xff, 0x9b, 0, 0, 0, 0, 0, 0, 0, 0})) return embedded(12);  // NAT64
  if (starts({0x20, 0x02})) return embedded(2);                                    // 6to4
  if (a[0] == 0xff) return AddressClass::kMulticast;
  if ((a[0] & 0xfe) == 0xfc) return AddressClass::kUniqueLocal;
  if (a[0] == 0xfe && (a[1] & 0xc0) == 0x80) return AddressClass::kLinkLocal;
  if (a[0] == 0xfe && (a[1] & 0xc0) == 0xc0) return AddressClass::kPrivate;  // site-local
  if (starts({0x20, 0x01, 0x0d, 0xb8}) || starts({0x01, 0, 0, 0, 0, 0, 0, 0})) {
    return AddressClass::kReserved;
  }
  return AddressClass::kPublic;
}

std::optional<AddressClass> ClassifyIpLiteral(std::string_view text) {
  const std::string s(text);
  std::array<std::uint8_t, 4> v4{};
  if (inet_pton(AF_INET, s.c_str(), v4.data()) == 1) return ClassifyIpv4(v4);
  std::array<std::uint8_t, 16> v6{};
  if (inet_pton(AF_INET6, s.c_str(), v6.data()) == 1) return ClassifyIpv6(v6);
  return std::nullopt;
}

Result<std::vector<std::string>> ResolveCallbackHost(const std::string& host, bool allow_private) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0) {
    return Status::NotFound("host '" + host + "' does not resolve (" + gai_strerror(rc) + ")");
  }
  std::vector<std::string> addresses;
  Status refused = Status::Ok();
  for (const addrinfo* ai = found; ai && refused.ok(); ai = ai->ai_next) {
    char text[INET6_ADDRSTRLEN] = {};
    AddressClass c = AddressClass::kReserved;
    if (ai->ai_family == AF_INET) {
      const auto* sin = reinterpret_cast<const sockaddr_in*>(ai->ai_addr);
      std::array<std::uint8_t, 4> bytes{};
      std::memcpy(bytes.data(), &sin->sin_addr, 4);
      c = ClassifyIpv4(bytes);
      inet_ntop(AF_INET, &sin->sin_addr, text, sizeof text);
    } else if (ai->ai_family == AF_INET6) {
      const auto* sin6 = reinterpret_cast<const sockaddr_in6*>(ai->ai_addr);
      std::array<std::uint8_t, 16> bytes{};
      std::memcpy(bytes.data(), &sin6->sin6_addr, 16);
      c = ClassifyIpv6(bytes);
      inet_ntop(AF_INET6, &sin6->sin6_addr, text, sizeof text);
    } else {
      continue;
    }
    if (c != AddressClass::kPublic && !allow_private) {
      refused = Status::InvalidArgument(
          "host '" + host + "' is or resolves to " + text + ", a " + AddressClassName(c) +
          " address; callbacks reach public addresses only (serve --allow-private-callbacks "
          "lifts this)");
    }
    if (std::find(addresses.begin(), addresses.end(), text) == addresses.end()) {
      addresses.push_back(text);
    }
  }
  freeaddrinfo(found);
  if (!refused.ok()) return refused;
  if (addresses.empty()) return Status::NotFound("host '" + host + "' has no IP address");
  return addresses;
}

}  // namespace jp::service
