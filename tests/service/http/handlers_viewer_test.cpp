#include "service/http/handlers_viewer.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <string>

namespace jp::service {
namespace {

HttpRequest Get(std::string path, std::string query = "") {
  HttpRequest r;
  r.method = "GET";
  r.path = std::move(path);
  r.query = std::move(query);
  return r;
}

std::string HeaderOf(const HttpResponse& res, std::string_view name) {
  const std::string* v = FindHeader(res.headers, name);
  return v ? *v : "";
}

// The bundle index.html names (web/build.mjs: viewer-<hash>.js).
std::string BundleName(const HttpResponse& page) {
  std::smatch m;
  const std::regex re("src=\"(viewer-[0-9a-f]+\\.js)\"");
  return std::regex_search(page.body, m, re) ? m[1].str() : "";
}

class HandlersViewer : public ::testing::Test {
 protected:
  void SetUp() override {
    if (ViewerAssets().empty()) GTEST_SKIP() << "built without Node.js: no viewer embedded";
  }
};

TEST_F(HandlersViewer, ServesThePageRevalidatedAndTheBundleImmutable) {
  HttpResponse page = HandleViewer(Get("/viewer/", "job=j1"), "");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(HeaderOf(page, "Cache-Control"), "no-cache");
  EXPECT_NE(HeaderOf(page, "Content-Security-Policy").find("default-src 'self'"),
            std::string::npos);
  EXPECT_EQ(HeaderOf(page, "X-Content-Type-Options"), "nosniff");
  const std::string bundle = BundleName(page);
  ASSERT_FALSE(bundle.empty()) << page.body;

  HttpResponse js = HandleViewer(Get("/viewer/" + bundle), bundle);
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(HeaderOf(js, "Cache-Control"), "public, max-age=31536000, immutable");
  EXPECT_GT(js.body.size(), 100000u);  // three.js is in it
  EXPECT_NE(HeaderOf(js, "ETag"), HeaderOf(page, "ETag"));
}

TEST_F(HandlersViewer, IfNoneMatchIs304WithoutBody) {
  HttpResponse page = HandleViewer(Get("/viewer/"), "");
  HttpRequest again = Get("/viewer/");
  again.headers.emplace_back("If-None-Match", HeaderOf(page, "ETag"));
  HttpResponse res = HandleViewer(again, "");
  EXPECT_EQ(res.status, 304);
  EXPECT_TRUE(res.body.empty());
  EXPECT_EQ(HeaderOf(res, "ETag"), HeaderOf(page, "ETag"));
  again.headers.back().second = "\"other\"";
  EXPECT_EQ(HandleViewer(again, "").status, 200);
}

TEST_F(HandlersViewer, WithoutTheSlashRedirectsKeepingTheQuery) {
  HttpResponse res = HandleViewer(Get("/viewer", "job=j1&x=%20"), "");
  EXPECT_EQ(res.status, 308);
  EXPECT_EQ(HeaderOf(res, "Location"), "/viewer/?job=j1&x=%20");
  EXPECT_EQ(HeaderOf(HandleViewer(Get("/viewer"), ""), "Location"), "/viewer/");
}

TEST_F(HandlersViewer, UnknownOrStrangeNamesAre404ProblemJson) {
  const std::string long_name(kMaxViewerAssetName + 1, 'a');
  for (const std::string& name :
       {std::string("nope.js"), std::string("../../etc/passwd"), std::string(".index.html"),
        std::string("index.html/"), std::string("viewer.js\0x", 11), std::string("a b.js"),
        long_name + ".js", std::string("cell-nope.json"), std::string("index.HTML")}) {
    HttpResponse res = HandleViewer(Get("/viewer/x"), name);
    EXPECT_EQ(res.status, 404) << name;
    EXPECT_EQ(res.content_type, "application/problem+json") << name;
    EXPECT_LT(res.body.size(), 400u) << name;  // the name is echoed bounded
  }
}

TEST_F(HandlersViewer, ServesTheReferenceCellsForTheArm) {
  for (const char* name : {"kr120r2500pro", "kr150r3100-2"}) {
    HttpResponse res = HandleViewer(Get("/viewer/x"), std::string("cell-") + name + ".json");
    ASSERT_EQ(res.status, 200) << name;
    EXPECT_EQ(res.content_type, "application/json");
    nlohmann::json doc = nlohmann::json::parse(res.body);
    EXPECT_EQ(doc["name"], name);
    EXPECT_TRUE(doc["kinematics"].contains("c4"));
    EXPECT_EQ(doc["kinematics"]["signs"].size(), 6u);
  }
}

}  // namespace
}  // namespace jp::service
