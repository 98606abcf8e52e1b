// The List page token: exactly 32 lowercase hex digits, (created_at_ms, seq), round trip.
#include "service/store/page_token.h"

#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(PageToken, EncodesTheCursorAsTwoFixedWidthHexFields) {
  EXPECT_EQ(EncodePageToken({1, 2}), "00000000000000010000000000000002");
  EXPECT_EQ(EncodePageToken({0x7fffffffffffffff, 255}), "7fffffffffffffff00000000000000ff");
}

TEST(PageToken, RoundTrips) {
  for (PageCursor c : {PageCursor{0, 0}, PageCursor{1'797'222'627'123, 42},
                       PageCursor{0x7fffffffffffffff, 0x7fffffffffffffff}}) {
    std::optional<PageCursor> back = DecodePageToken(EncodePageToken(c));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, c);
  }
}

TEST(PageToken, RejectsAnythingElse) {
  const std::string good = EncodePageToken({1'797'222'627'123, 5});
  ASSERT_TRUE(DecodePageToken(good).has_value());
  EXPECT_FALSE(DecodePageToken("").has_value());
  EXPECT_FALSE(DecodePageToken(good + "0").has_value());
  EXPECT_FALSE(DecodePageToken(good.substr(1)).has_value());
  EXPECT_FALSE(DecodePageToken("0000000000000001000000000000000A").has_value());  // uppercase
  EXPECT_FALSE(DecodePageToken("80000000000000000000000000000001").has_value());  // negative
  EXPECT_FALSE(DecodePageToken("00000000000000018000000000000000").has_value());  // negative seq
  EXPECT_FALSE(DecodePageToken("000000000000000g0000000000000001").has_value());
  EXPECT_FALSE(DecodePageToken(std::string(32, ' ')).has_value());
}

}  // namespace
}  // namespace jp::service
