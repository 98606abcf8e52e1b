#include "service/callback/callback_signature.h"

#include <gtest/gtest.h>

namespace jp::service {
namespace {

// The published example (RFC 4231 style; Wikipedia's HMAC page): an independent reference.
TEST(HmacSha256Hex, MatchesTheKnownExample) {
  EXPECT_EQ(HmacSha256Hex("key", "The quick brown fox jumps over the lazy dog"),
            "f7bc83f430538424b13298e6aa6fb143ef4d59a14946175997479dbc2d1a3cd8");
}

// README "Callbacks" shows this example; a receiver's own HMAC must give the same digits.
TEST(CallbackSignature, IsTheTimestampAndTheHmacOfTimestampDotBody) {
  EXPECT_EQ(CallbackSignature("jampacker-example-secret-0123456789abcdef", 1700000000,
                              R"({"id":"j1","status":"succeeded"})"),
            "t=1700000000,v1=74739a53d362ca0344a499572d8a8ed7583ca8b5e23cec730eba4633f9eb9724");
  // The timestamp is signed: the same body at another time has another signature.
  EXPECT_NE(CallbackSignature("k", 1, "{}").substr(5), CallbackSignature("k", 2, "{}").substr(5));
}

}  // namespace
}  // namespace jp::service
