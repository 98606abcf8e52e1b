// ParseArguments, the one argument parser of `pack`, `check` and `serve` (CLI11 underneath).
#include "service/cli/cli_common.h"

#include <gtest/gtest.h>

namespace jp::cli {
namespace {

const std::vector<std::string> kWithValue = {"--planner", "-o", "--output"};

TEST(ParseArguments, ReadsValuesBothWaysAndPositionalsInOrder) {
  Result<Arguments> a =
      ParseArguments({"in.json", "--planner", "ep-ffd", "-o=out.json", "-"}, kWithValue);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->positional, (std::vector<std::string>{"in.json", "-"}));
  EXPECT_EQ(a->values.at("--planner"), "ep-ffd");
  EXPECT_EQ(a->values.at("-o"), "out.json");
  EXPECT_EQ(a->values.count("--output"), 0u);
  EXPECT_FALSE(a->help);
}

TEST(ParseArguments, TheLastValueWinsAndDashDashEndsOptions) {
  Result<Arguments> a =
      ParseArguments({"--planner=jampack", "--planner", "ep-ffd", "--", "-o", "--x"}, kWithValue);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->values.at("--planner"), "ep-ffd");
  EXPECT_EQ(a->positional, (std::vector<std::string>{"-o", "--x"}));
  EXPECT_EQ(a->values.count("-o"), 0u);
}

TEST(ParseArguments, HelpAnywhere) {
  for (const char* flag : {"-h", "--help"}) {
    Result<Arguments> a = ParseArguments({"x.json", flag}, kWithValue);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    EXPECT_TRUE(a->help);
  }
}

TEST(ParseArguments, UnknownOptionsAndMissingValuesNameTheOption) {
  Result<Arguments> unknown = ParseArguments({"--bogus=1", "x.json"}, kWithValue);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(unknown.status().message(), "unknown option '--bogus'");
  EXPECT_EQ(ParseArguments({"-x"}, {}).status().message(), "unknown option '-x'");
  Result<Arguments> missing = ParseArguments({"x.json", "-o"}, kWithValue);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message(), "option '-o' needs a value");
}

}  // namespace
}  // namespace jp::cli
