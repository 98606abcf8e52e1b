#include "service/common/ip_classify.h"

#include <string>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

struct Case {
  const char* address;
  AddressClass expected;
};

// The SSRF table: every class, IPv4 and IPv6, the edges of each range, and IPv6 forms that
// carry an IPv4 address (mapped, NAT64, 6to4) judged by that address.
TEST(ClassifyIpLiteral, ClassifiesEveryRange) {
  const Case cases[] = {
      {"0.0.0.0", AddressClass::kUnspecified},
      {"::", AddressClass::kUnspecified},
      {"127.0.0.1", AddressClass::kLoopback},
      {"127.255.255.254", AddressClass::kLoopback},
      {"::1", AddressClass::kLoopback},
      {"10.0.0.1", AddressClass::kPrivate},
      {"10.255.255.255", AddressClass::kPrivate},
      {"172.16.0.1", AddressClass::kPrivate},
      {"172.31.255.255", AddressClass::kPrivate},
      {"172.15.255.255", AddressClass::kPublic},
      {"172.32.0.0", AddressClass::kPublic},
      {"192.168.1.1", AddressClass::kPrivate},
      {"100.64.0.1", AddressClass::kPrivate},
      {"100.127.255.255", AddressClass::kPrivate},
      {"100.128.0.0", AddressClass::kPublic},
      {"fec0::1", AddressClass::kPrivate},
      {"169.254.169.254", AddressClass::kLinkLocal},  // the cloud metadata service
      {"fe80::1", AddressClass::kLinkLocal},
      {"febf::1", AddressClass::kLinkLocal},
      {"fc00::1", AddressClass::kUniqueLocal},
      {"fd12:3456::1", AddressClass::kUniqueLocal},
      {"224.0.0.1", AddressClass::kMulticast},
      {"239.255.255.255", AddressClass::kMulticast},
      {"ff02::1", AddressClass::kMulticast},
      {"0.1.2.3", AddressClass::kReserved},
      {"192.0.2.1", AddressClass::kReserved},
      {"198.18.0.1", AddressClass::kReserved},
      {"240.0.0.1", AddressClass::kReserved},
      {"255.255.255.255", AddressClass::kReserved},
      {"2001:db8::1", AddressClass::kReserved},
      {"::10.0.0.1", AddressClass::kReserved},  // IPv4-compatible (deprecated)
      {"::ffff:127.0.0.1", AddressClass::kLoopback},
      {"::ffff:7f00:1", AddressClass::kLoopback},  // the same, in hex
      {"::ffff:10.1.2.3", AddressClass::kPrivate},
      {"::ffff:169.254.169.254", AddressClass::kLinkLocal},
      {"::ffff:0.0.0.0", AddressClass::kUnspecified},
      {"::ffff:8.8.8.8", AddressClass::kPublic},
      {"64:ff9b::127.0.0.1", AddressClass::kLoopback},
      {"2002:c0a8:0101::1", AddressClass::kPrivate},  // 6to4 of 192.168.1.1
      {"8.8.8.8", AddressClass::kPublic},
      {"93.184.216.34", AddressClass::kPublic},
      {"2606:4700::1111", AddressClass::kPublic},
      {"2a00:1450:4001::200e", AddressClass::kPublic},
  };
  for (const Case& c : cases) {
    std::optional<AddressClass> got = ClassifyIpLiteral(c.address);
    ASSERT_TRUE(got) << c.address;
    EXPECT_EQ(AddressClassName(*got), std::string(AddressClassName(c.expected))) << c.address;
  }
}

TEST(ClassifyIpLiteral, OnlyTakesAddressLiterals) {
  for (const char* text : {"", "localhost", "127.1", "0x7f.0.0.1", "2130706433", "[::1]",
                           "fe80::1%eth0", "1.2.3.4.5", "::ffff:1.2.3"}) {
    EXPECT_FALSE(ClassifyIpLiteral(text)) << text;
  }
}

// Names resolve, and every address they resolve to is judged: "localhost" and the shorthand
// forms inet_aton accepts (127.1) are loopback however they are spelt.
TEST(ResolveCallbackHost, RefusesNamesThatReachPrivateAddresses) {
  for (const char* host : {"localhost", "127.1", "2130706433", "::1", "::ffff:127.0.0.1"}) {
    Result<std::vector<std::string>> refused = ResolveCallbackHost(host, false);
    ASSERT_FALSE(refused.ok()) << host;
    EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument) << host;
    EXPECT_NE(refused.status().message().find("loopback"), std::string::npos)
        << refused.status().message();
    EXPECT_NE(refused.status().message().find("--allow-private-callbacks"), std::string::npos);
  }
  Result<std::vector<std::string>> allowed = ResolveCallbackHost("127.0.0.1", true);
  ASSERT_TRUE(allowed.ok()) << allowed.status().ToString();
  EXPECT_EQ(*allowed, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(ResolveCallbackHost("no-such-host.invalid", true).status().code(),
            StatusCode::kNotFound);
}

}  // namespace
}  // namespace jp::service
