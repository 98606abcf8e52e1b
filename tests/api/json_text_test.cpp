// Order and plan text -> JSON document (api/json_text.cpp), through ParseOrder: syntax errors,
// the nesting limit, repeated member names, and what their messages may quote.
#include "api/json_text.h"

#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "api/order_json.h"

namespace jp::api {
namespace {

TEST(ParseOrderText, SyntaxErrorsAreFlagged) {
  for (const char* text : {"", "{", "{\"bin\": NaN}", "[1,]", "{} extra"}) {
    ValidationErrors errors;
    EXPECT_FALSE(ParseOrder(text, &errors)) << text;
    EXPECT_TRUE(errors.syntax) << text;
    ASSERT_EQ(errors.errors.size(), 1u) << text;
    EXPECT_EQ(errors.errors[0].pointer, "");
    EXPECT_NE(errors.errors[0].message.find("parse error"), std::string::npos)
        << errors.errors[0].message;
  }
}

TEST(ParseOrderText, NumbersBeyondDoubleAreSyntaxErrors) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(R"({"bin": {"size": [1e400, 1, 1]}})", &errors));
  EXPECT_TRUE(errors.syntax);
  EXPECT_EQ(errors.Summary(), "number overflow parsing '1e400'");
}

TEST(ParseOrderText, DeepNestingIsRefusedWithoutRecursion) {
  const int depth = 100000;
  std::string text = "{\"bin\": " + std::string(depth, '[') + std::string(depth, ']') + "}";
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(text, &errors));
  EXPECT_FALSE(errors.syntax);
  EXPECT_EQ(errors.Summary(), "must not nest arrays and objects deeper than 32 levels");
}

TEST(ParseOrderText, NestingUpToTheLimitIsAccepted) {
  // The document itself is level 1, "x" adds 31 more: exactly the limit.
  std::string text =
      R"({"bin": {"size": [10, 10, 10]}, "items": [{"sku": "A", "size": [1, 1, 1]}], "x": )" +
      std::string(31, '[') + std::string(31, ']') + "}";
  ValidationErrors errors;
  EXPECT_TRUE(ParseOrder(text, &errors)) << errors.Summary();
  std::string deeper =
      R"({"bin": {"size": [10, 10, 10]}, "items": [{"sku": "A", "size": [1, 1, 1]}], "x": )" +
      std::string(32, '[') + std::string(32, ']') + "}";
  EXPECT_FALSE(ParseOrder(deeper, &errors));
}

TEST(ParseOrderText, ManyObjectsParseInLinearTime) {
  // 200k objects in one array: a parser that rescans the array per element would take minutes.
  std::string text =
      R"({"bin": {"size": [10, 10, 10]}, "items": [{"sku": "A", "size": [1, 1, 1]}], "x": [)";
  for (int i = 0; i < 200000; ++i) text += i ? ",{}" : "{}";
  text += "]}";
  const auto start = std::chrono::steady_clock::now();
  ValidationErrors errors;
  EXPECT_TRUE(ParseOrder(text, &errors)) << errors.Summary();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST(ParseOrderText, DuplicateMembersAreRefusedWithTheirPointer) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(R"({"bin": {"size": [10, 10, 10]},
      "items": [{"sku": "A", "size": [1, 1, 1]},
                {"sku": "B", "size": [1, 1, 1], "quantity": 1, "quantity": 5}]})",
                          &errors));
  EXPECT_FALSE(errors.syntax);
  EXPECT_EQ(errors.Summary(), "/items/1/quantity: duplicates an earlier member of the same object");
  // Every repeat, at any depth, with pointer escaping (RFC 6901); unknown members count too.
  EXPECT_FALSE(ParseOrder(R"({"bin": {"size": [10, 10, 10]}, "bin": {},
      "items": [{"sku": "A", "size": [1, 1, 1], "x": [[], [{"a/b~": 1, "a/b~": 2}]]}]})",
                          &errors));
  EXPECT_EQ(errors.Summary(),
            "/bin: duplicates an earlier member of the same object; "
            "/items/0/x/1/0/a~1b~0: duplicates an earlier member of the same object");
  // The same name in sibling or nested objects is no repeat.
  EXPECT_TRUE(ParseOrder(R"({"bin": {"size": [10, 10, 10], "x": {"size": 1}},
      "items": [{"sku": "A", "size": [1, 1, 1]}, {"sku": "B", "size": [1, 1, 1]}]})",
                         &errors))
      << errors.Summary();
}

TEST(ParseOrderText, DuplicateMemberPointersDoNotEchoHugeNames) {
  const std::string name(100000, 'k');
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(
      R"({"bin": {"size": [1, 1, 1]}, ")" + name + R"(": 1, ")" + name + R"(": 2, "items": []})",
      &errors));
  ASSERT_EQ(errors.errors.size(), 1u);
  EXPECT_EQ(errors.errors[0].pointer, "/" + std::string(64, 'k') + "... (100000 bytes)");
}

TEST(ParseOrderText, DuplicateMembersAreCapped) {
  std::string text = R"({"bin": {"size": [1, 1, 1]}, "items": [)";
  for (int i = 0; i < 150; ++i) text += std::string(i ? "," : "") + R"({"a": 1, "a": 2})";
  text += "]}";
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(text, &errors));
  ASSERT_EQ(errors.errors.size(), 101u);
  EXPECT_EQ(errors.errors[99].pointer, "/items/99/a");
  EXPECT_EQ(errors.errors[100].message, "50 more duplicate members not shown");
}

TEST(ParseOrderText, SyntaxErrorsDoNotEchoHugeTokens) {
  // nlohmann quotes the token it stopped in; an unterminated 1 MB string is one token.
  const std::string text = R"({"order_id": ")" + std::string(1 << 20, 'x');
  ValidationErrors errors;
  EXPECT_FALSE(ParseOrder(text, &errors));
  EXPECT_TRUE(errors.syntax);
  ASSERT_EQ(errors.errors.size(), 1u);
  EXPECT_LT(errors.errors[0].message.size(), 300u) << errors.errors[0].message.substr(0, 300);
  EXPECT_NE(errors.errors[0].message.find("parse error"), std::string::npos);
}

}  // namespace
}  // namespace jp::api
