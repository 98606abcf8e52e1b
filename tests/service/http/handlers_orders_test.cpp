// The request-header rules of POST /v1/orders: Prefer: wait, Idempotency-Key, Content-Type
// (JSON, or a VMAC order.xml).
#include "service/http/handlers_orders.h"

#include <string>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(HttpHelpers, PreferWait) {
  EXPECT_EQ(PreferWaitSeconds("wait=5"), 5);
  EXPECT_EQ(PreferWaitSeconds("respond-async, wait=10"), 10);
  EXPECT_EQ(PreferWaitSeconds(" Wait = 3 ; foo"), 3);
  EXPECT_EQ(PreferWaitSeconds("wait=\"7\""), 7);
  EXPECT_EQ(PreferWaitSeconds("wait=600"), 60);  // capped
  EXPECT_EQ(PreferWaitSeconds("wait=0"), 0);
  EXPECT_EQ(PreferWaitSeconds(""), std::nullopt);
  EXPECT_EQ(PreferWaitSeconds("respond-async"), std::nullopt);
  EXPECT_EQ(PreferWaitSeconds("wait=-1"), std::nullopt);
  EXPECT_EQ(PreferWaitSeconds("wait=1.5"), std::nullopt);
  // A huge number means the most, not "no preference".
  EXPECT_EQ(PreferWaitSeconds("wait=99999999999999"), 60);
  EXPECT_EQ(PreferWaitSeconds("wait=" + std::string(5000, '9')), 60);
  EXPECT_EQ(PreferWaitSeconds("wait=0000000000000000000000007"), 7);
  EXPECT_EQ(PreferWaitSeconds("wait=99999999999999x"), std::nullopt);
}

TEST(HttpHelpers, IdempotencyKey) {
  EXPECT_TRUE(IsValidIdempotencyKey("a"));
  EXPECT_TRUE(IsValidIdempotencyKey("order 42 / retry ~!"));
  EXPECT_TRUE(IsValidIdempotencyKey(std::string(255, 'k')));
  EXPECT_FALSE(IsValidIdempotencyKey(""));
  EXPECT_FALSE(IsValidIdempotencyKey(std::string(256, 'k')));
  EXPECT_FALSE(IsValidIdempotencyKey("tab\there"));
  EXPECT_FALSE(IsValidIdempotencyKey("caf\xc3\xa9"));
}

TEST(HttpHelpers, JsonMediaType) {
  EXPECT_TRUE(IsJsonMediaType("application/json"));
  EXPECT_TRUE(IsJsonMediaType("Application/JSON; charset=utf-8"));
  EXPECT_FALSE(IsJsonMediaType(""));
  EXPECT_FALSE(IsJsonMediaType("text/plain"));
  EXPECT_FALSE(IsJsonMediaType("application/json-patch+json"));
  EXPECT_FALSE(IsJsonMediaType("application/xml"));
}

TEST(HttpHelpers, XmlMediaType) {
  EXPECT_TRUE(IsXmlMediaType("application/xml"));
  EXPECT_TRUE(IsXmlMediaType("text/xml"));
  EXPECT_TRUE(IsXmlMediaType(" Application/XML ; charset=utf-8"));
  EXPECT_FALSE(IsXmlMediaType(""));
  EXPECT_FALSE(IsXmlMediaType("application/json"));
  EXPECT_FALSE(IsXmlMediaType("application/xhtml+xml"));
  EXPECT_FALSE(IsXmlMediaType("text/xml-external-parsed-entity"));
}

}  // namespace
}  // namespace jp::service
