// application/problem+json documents and the truncation of echoed client input.
#include "service/http/problem.h"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace jp::service {
namespace {

using nlohmann::json;

TEST(HttpHelpers, EchoedInputIsTruncated) {
  EXPECT_EQ(Echo("j0123"), "j0123");
  EXPECT_EQ(Echo(std::string(kMaxEcho, 'a')), std::string(kMaxEcho, 'a'));
  std::string long_id(10000, 'x');
  std::string echoed = Echo(long_id);
  EXPECT_EQ(echoed, std::string(kMaxEcho, 'x') + "\xE2\x80\xA6");
  // Never cut a UTF-8 character in two: "é" is 2 bytes, straddling the cut here.
  std::string accents = std::string(kMaxEcho - 1, 'a') + "\xC3\xA9" + "tail";
  EXPECT_EQ(Echo(accents), std::string(kMaxEcho - 1, 'a') + "\xE2\x80\xA6");
  json doc = json::parse(Problem(404, "not-found", "no job with id '" + Echo(long_id) + "'").body);
  EXPECT_LT(doc["detail"].get<std::string>().size(), 200u);
}

TEST(HttpHelpers, ProblemDocument) {
  HttpResponse res = Problem(422, "validation", "bad order", {{"/items/0/size/0", "must be > 0"}});
  EXPECT_EQ(res.status, 422);
  EXPECT_EQ(res.content_type, "application/problem+json");
  json doc = json::parse(res.body);
  EXPECT_EQ(doc["type"], "urn:jampacker:problem:validation");
  EXPECT_EQ(doc["status"], 422);
  EXPECT_EQ(doc["detail"], "bad order");
  EXPECT_TRUE(doc["title"].is_string());
  EXPECT_EQ(doc["errors"][0]["pointer"], "/items/0/size/0");
  EXPECT_FALSE(json::parse(Problem(404, "not-found", "x").body).contains("errors"));
  // Invalid UTF-8 echoed from input must not throw.
  EXPECT_NO_THROW(Problem(400, "bad-request", "bad \xff byte"));
}

}  // namespace
}  // namespace jp::service
