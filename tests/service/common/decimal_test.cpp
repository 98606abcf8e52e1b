#include "service/common/decimal.h"

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(Decimal, ReadsDigitsWithinTheRange) {
  EXPECT_EQ(ParseDecimal("0", 0, 10), 0);
  EXPECT_EQ(ParseDecimal("007", 0, 10), 7);
  EXPECT_EQ(ParseDecimal("65535", 0, 65535), 65535);
  EXPECT_EQ(ParseDecimal("9223372036854775807", 0, INT64_MAX), INT64_MAX);
}

TEST(Decimal, RejectsAnythingElse) {
  for (const char* bad : {"", "-1", "+1", " 1", "1 ", "1.0", "1e3", "0x10", "abc", "12a"}) {
    EXPECT_EQ(ParseDecimal(bad, INT64_MIN, INT64_MAX), std::nullopt) << bad;
  }
  EXPECT_EQ(ParseDecimal("70000", 0, 65535), std::nullopt);
  EXPECT_EQ(ParseDecimal("0", 1, 1024), std::nullopt);
  EXPECT_EQ(ParseDecimal("9223372036854775808", 0, INT64_MAX), std::nullopt);
  EXPECT_EQ(ParseDecimal("99999999999999999999999", 0, INT64_MAX), std::nullopt);
}

TEST(Decimal, CappedReadsHugeNumbersAsTheCap) {
  EXPECT_EQ(ParseDecimalCapped("5", 60), 5);
  EXPECT_EQ(ParseDecimalCapped("61", 60), 60);
  EXPECT_EQ(ParseDecimalCapped("99999999999999999999999999", 60), 60);
  EXPECT_EQ(ParseDecimalCapped("", 60), std::nullopt);
  EXPECT_EQ(ParseDecimalCapped("-1", 60), std::nullopt);
  EXPECT_EQ(ParseDecimalCapped("1s", 60), std::nullopt);
}

}  // namespace
}  // namespace jp::service
