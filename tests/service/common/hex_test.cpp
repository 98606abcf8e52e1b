#include "service/common/hex.h"

#include <string>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(Hex, EncodesEveryByteAsTwoLowerCaseDigits) {
  EXPECT_EQ(HexEncode(""), "");
  EXPECT_EQ(HexEncode(std::string("\x00\x0f\xa5\xff", 4)), "000fa5ff");
}

TEST(Hex, AppendsFixedWidthMostSignificantFirst) {
  std::string out = "j";
  AppendHex(0xabcULL, 8, &out);
  EXPECT_EQ(out, "j00000abc");
  out.clear();
  AppendHex(~0ULL, 16, &out);
  EXPECT_EQ(out, "ffffffffffffffff");
}

TEST(Hex, ParsesWhatItWritesAndNothingElse) {
  std::string out;
  AppendHex(0x0123456789abcdefULL, 16, &out);
  EXPECT_EQ(ParseHex(out), 0x0123456789abcdefULL);
  EXPECT_EQ(ParseHex("0"), 0u);
  for (const char* bad : {"", "12345678901234567", "12G", "-1", "+1", "0x1", " 1", "1 ", "AB"}) {
    EXPECT_EQ(ParseHex(bad), std::nullopt) << bad;
  }
}

}  // namespace
}  // namespace jp::service
