// Request parsing helpers: query strings, path segments, request-target forms, headers.
#include "service/http/http_message.h"

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(HttpHelpers, Query) {
  std::vector<std::pair<std::string, std::string>> q;
  ASSERT_TRUE(ParseQuery("status=queued&limit=5&&page_token=a%2Bb+c&flag", &q));
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(q[0], (std::pair<std::string, std::string>{"status", "queued"}));
  EXPECT_EQ(q[2].second, "a+b c");
  EXPECT_EQ(q[3], (std::pair<std::string, std::string>{"flag", ""}));
  EXPECT_FALSE(ParseQuery("a=%zz", &q));
  EXPECT_FALSE(ParseQuery("a=%4", &q));
}

TEST(HttpHelpers, PathSegmentDecoding) {
  std::string out;
  ASSERT_TRUE(PercentDecodeSegment("j%6A%2f+x", &out));
  EXPECT_EQ(out, "jj/+x");
  EXPECT_FALSE(PercentDecodeSegment("%", &out));
  EXPECT_FALSE(PercentDecodeSegment("a%4", &out));
  EXPECT_FALSE(PercentDecodeSegment("%x1", &out));
}

TEST(HttpHelpers, RequestTargetForms) {
  std::string_view path, query;
  SplitTarget("/v1/jobs?limit=5", &path, &query);
  EXPECT_EQ(path, "/v1/jobs");
  EXPECT_EQ(query, "limit=5");
  SplitTarget("/healthz", &path, &query);
  EXPECT_EQ(path, "/healthz");
  EXPECT_EQ(query, "");
  // Absolute form (RFC 9112 3.2.2): the authority is dropped.
  SplitTarget("http://127.0.0.1:8080/healthz", &path, &query);
  EXPECT_EQ(path, "/healthz");
  EXPECT_EQ(query, "");
  SplitTarget("HTTPS://example.com/v1/jobs?status=queued", &path, &query);
  EXPECT_EQ(path, "/v1/jobs");
  EXPECT_EQ(query, "status=queued");
  SplitTarget("http://example.com", &path, &query);
  EXPECT_EQ(path, "/");
  SplitTarget("http://example.com?x=1", &path, &query);
  EXPECT_EQ(path, "/");
  EXPECT_EQ(query, "x=1");
  // Other forms are left for the router to refuse.
  SplitTarget("*", &path, &query);
  EXPECT_EQ(path, "*");
  SplitTarget("ftp://example.com/healthz", &path, &query);
  EXPECT_EQ(path, "ftp://example.com/healthz");
}

TEST(HttpHelpers, Headers) {
  HeaderList h = {{"Content-Type", "application/json"}, {"X-Empty", ""}};
  ASSERT_NE(FindHeader(h, "content-type"), nullptr);
  EXPECT_EQ(*FindHeader(h, "CONTENT-TYPE"), "application/json");
  EXPECT_NE(FindHeader(h, "x-empty"), nullptr);
  EXPECT_EQ(FindHeader(h, "missing"), nullptr);
}

}  // namespace
}  // namespace jp::service
