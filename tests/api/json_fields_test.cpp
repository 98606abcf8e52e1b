// Typed field reads that record "pointer: message" errors, and the quoting helpers they use.
#include "api/json_fields.h"

#include <array>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace jp::api {
namespace {

using nlohmann::json;

std::vector<std::string> Lines(const ValidationErrors& errors) {
  std::vector<std::string> out;
  for (const FieldError& e : errors.errors) out.push_back(e.pointer + ": " + e.message);
  return out;
}

TEST(JsonFields, WholeNumbersPrintAsIntegers) {
  EXPECT_EQ(FormatNumber(1200.0), "1200");
  EXPECT_EQ(FormatNumber(0.5), "0.5");
  EXPECT_TRUE(JsonNumber(3.0).is_number_integer());
  EXPECT_TRUE(JsonNumber(1e300).is_number_float());  // beyond 2^53 the double is kept
}

TEST(JsonFields, ExcerptCutsAtACharacterBoundary) {
  EXPECT_EQ(Excerpt("short"), "short");
  EXPECT_EQ(Excerpt(std::string(100, 'x')), std::string(64, 'x') + "... (100 bytes)");
  // "é" is 2 bytes and would straddle the cut at 4 bytes.
  EXPECT_EQ(Excerpt("abc\xC3\xA9xyz", 4), "abc... (8 bytes)");
}

TEST(JsonFields, PointerTokensAreEscaped) {
  EXPECT_EQ(PointerToken("a/b~c"), "a~1b~0c");
  EXPECT_EQ(PointerToken(std::string(1000, 'k')), std::string(64, 'k') + "... (1000 bytes)");
}

TEST(JsonFields, ReaderRecordsEveryProblemAtItsPointer) {
  ValidationErrors errors;
  FieldReader reader(&errors, 10);
  json doc = json::parse(R"({"n": "x", "k": 2.5, "c": "red", "t": [1, "a"]})");
  EXPECT_FALSE(reader.failed());
  EXPECT_EQ(reader.Member(doc, "missing", "/missing", true), nullptr);
  EXPECT_EQ(reader.Member(doc, "optional", "/optional", false), nullptr);
  EXPECT_FALSE(reader.Number(doc["n"], "/n"));
  EXPECT_FALSE(reader.Integer(doc["k"], "/k", 0, 10, "must be a whole number in [0, 10]"));
  EXPECT_FALSE(reader.OneOf(doc["c"], "/c", {"any", "none"}));
  EXPECT_FALSE(reader.Triple(doc["t"], "/t"));
  EXPECT_FALSE(reader.Object(doc["t"], "/t"));
  EXPECT_TRUE(reader.failed());
  EXPECT_EQ(Lines(errors), (std::vector<std::string>{
                               "/missing: is required",
                               "/n: must be a number",
                               "/k: must be a whole number in [0, 10]",
                               "/c: must be one of any, none",
                               "/t: must be an array of 3 numbers",
                               "/t: must be an object",
                           }));
}

TEST(JsonFields, ReaderAcceptsGoodValues) {
  ValidationErrors errors;
  FieldReader reader(&errors, 10);
  EXPECT_EQ(reader.Integer(json(4.0), "/q", 1, 5, "m"), 4);
  EXPECT_EQ(reader.NumberIn(json(0.5), "/s", 0, 1, "m"), 0.5);
  EXPECT_EQ(reader.Bool(json(true), "/b"), true);
  EXPECT_EQ(reader.Text(json("abc"), "/t", 3, true), "abc");
  EXPECT_EQ(reader.Triple(json::parse("[1, 2, 3]"), "/d"), (std::array<double, 3>{1, 2, 3}));
  EXPECT_FALSE(reader.failed());
  EXPECT_TRUE(errors.errors.empty());
}

TEST(JsonFields, TextStatesTheLimitNeverTheValue) {
  ValidationErrors errors;
  FieldReader reader(&errors, 10);
  EXPECT_FALSE(reader.Text(json(std::string(1000, 'x')), "/sku", 8, true));
  EXPECT_FALSE(reader.Text(json(""), "/sku", 8, true));
  EXPECT_FALSE(reader.Text(json("a\tb"), "/sku", 8, false));
  EXPECT_EQ(Lines(errors), (std::vector<std::string>{
                               "/sku: must be a non-empty string of at most 8 bytes (this one "
                               "has 1000)",
                               "/sku: must be a non-empty string of at most 8 bytes",
                               "/sku: must not contain control characters",
                           }));
}

TEST(JsonFields, ErrorsBeyondTheCapAreSummarised) {
  ValidationErrors errors;
  FieldReader reader(&errors, 2);
  for (int i = 0; i < 5; ++i) reader.Fail("/items/" + std::to_string(i), "bad");
  reader.Finish();
  EXPECT_EQ(Lines(errors), (std::vector<std::string>{"/items/0: bad", "/items/1: bad",
                                                     ": 3 more errors not shown"}));
}

}  // namespace
}  // namespace jp::api
