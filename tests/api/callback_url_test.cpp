#include "api/callback_url.h"

#include <string>

#include <gtest/gtest.h>

namespace jp::api {
namespace {

CallbackUrl Parsed(const std::string& text) {
  std::string why;
  std::optional<CallbackUrl> url = ParseCallbackUrl(text, &why);
  EXPECT_TRUE(url) << text << ": " << why;
  return url.value_or(CallbackUrl{});
}

std::string Why(const std::string& text) {
  std::string why;
  EXPECT_FALSE(ParseCallbackUrl(text, &why)) << text;
  return why;
}

TEST(ParseCallbackUrl, SplitsSchemeHostPortAndTarget) {
  CallbackUrl a = Parsed("https://WMS.Example.com/hooks/jp?x=1&y=%2F");
  EXPECT_TRUE(a.https);
  EXPECT_EQ(a.host, "wms.example.com");
  EXPECT_FALSE(a.ip_literal);
  EXPECT_EQ(a.port, 443);
  EXPECT_EQ(a.target, "/hooks/jp?x=1&y=%2F");

  CallbackUrl b = Parsed("HTTP://10.1.2.3:8081");
  EXPECT_FALSE(b.https);
  EXPECT_EQ(b.host, "10.1.2.3");
  EXPECT_TRUE(b.ip_literal);
  EXPECT_EQ(b.port, 8081);
  EXPECT_EQ(b.target, "/");

  CallbackUrl c = Parsed("http://[::FFFF:127.0.0.1]:9/?q");
  EXPECT_EQ(c.host, "::ffff:127.0.0.1");
  EXPECT_TRUE(c.ip_literal);
  EXPECT_EQ(c.port, 9);
  EXPECT_EQ(c.target, "/?q");

  EXPECT_EQ(Parsed("http://[2001:db8::1]/").port, 80);
  EXPECT_EQ(Parsed("http://host.example./a").host, "host.example.");
}

TEST(ParseCallbackUrl, RefusesWhatItCannotDeliverSafely) {
  EXPECT_NE(Why("ftp://example.com/").find("http"), std::string::npos);
  EXPECT_NE(Why("example.com/hook").find("http"), std::string::npos);
  EXPECT_NE(Why("file:///etc/passwd").find("http"), std::string::npos);
  EXPECT_NE(Why("http://user:pw@example.com/").find("user information"), std::string::npos);
  EXPECT_NE(Why("http://example.com/a#frag").find("fragment"), std::string::npos);
  EXPECT_NE(Why("http://example.com:0/").find("port"), std::string::npos);
  EXPECT_NE(Why("http://example.com:65536/").find("port"), std::string::npos);
  EXPECT_NE(Why("http://example.com:/").find("port"), std::string::npos);
  EXPECT_NE(Why("http://example.com:8x/").find("port"), std::string::npos);
  EXPECT_NE(Why("http:///path").find("host"), std::string::npos);
  EXPECT_NE(Why("http://exa_mple.com/").find("host"), std::string::npos);
  EXPECT_NE(Why("http://a..b/").find("host"), std::string::npos);
  EXPECT_NE(Why("http://" + std::string(64, 'a') + ".com/").find("host"), std::string::npos);
  EXPECT_NE(Why("http://[::1/").find("unclosed"), std::string::npos);
  EXPECT_NE(Why("http://[fe80::1%25eth0]/").find("IPv6"), std::string::npos);
  EXPECT_NE(Why("http://[::1]x/").find("after"), std::string::npos);
  EXPECT_NE(Why("http://example.com/a b").find("escaped"), std::string::npos);
  EXPECT_NE(Why("http://example.com/\r\nX: y").find("escaped"), std::string::npos);
  EXPECT_NE(Why("http://example.com/%zz").find("hex"), std::string::npos);
  EXPECT_NE(Why("http://example.com/%4").find("hex"), std::string::npos);
}

TEST(ParseCallbackUrl, IsBoundedInLength) {
  const std::string head = "http://example.com/";
  std::string longest = head + std::string(kMaxCallbackUrlBytes - head.size(), 'a');
  EXPECT_EQ(Parsed(longest).target.size(), kMaxCallbackUrlBytes - head.size() + 1);
  EXPECT_NE(Why(longest + "a").find(std::to_string(kMaxCallbackUrlBytes)), std::string::npos);
}

}  // namespace
}  // namespace jp::api
