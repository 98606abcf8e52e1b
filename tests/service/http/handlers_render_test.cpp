// GET /v1/jobs/{id}/bins/{k}.png|.svg against an in-memory store: the picture, its ETag, and
// every refusal (bad k, step, width; unknown job or bin; a job without a plan).
#include "service/http/handlers_render.h"

#include <gtest/gtest.h>

#include "service/store/memory_job_store.h"

namespace jp::service {
namespace {

constexpr char kPlan[] = R"({"order_id": "PO-3", "units": "mm", "bins": [
  {"index": 0, "size": [1200, 800, 1000], "placements": [
    {"sku": "A", "unit": 0, "position": [0, 0, 0], "size": [600, 400, 300], "sequence": 0},
    {"sku": "B", "unit": 0, "position": [600, 0, 0], "size": [600, 400, 300], "sequence": 1}]}],
  "unpacked": []})";

class BinPictureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ctx_.store = &store_;
    ctx_.config = &config_;
    NewJob job;
    job.order_json = "{}";
    done_ = store_.Create(job, 0)->job.id;
    queued_ = store_.Create(job, 0)->job.id;
    ASSERT_TRUE(store_.ClaimNext("w", 1000, 1).ok());
    ASSERT_TRUE(store_.Finish(done_, "w", JobStatus::kSucceeded, kPlan, "", 2).ok());
  }

  HttpResponse Get(const std::string& path, const std::string& query = "",
                   const std::string& if_none_match = "") {
    HttpRequest request;
    request.method = "GET";
    request.path = path;
    request.query = query;
    if (!if_none_match.empty()) request.headers.push_back({"If-None-Match", if_none_match});
    return HandleGetBinPicture(ctx_, request, Route("GET", path));
  }

  MemoryJobStore store_;
  ServerConfig config_;
  HandlerContext ctx_;
  std::string done_, queued_;
};

TEST_F(BinPictureTest, PngAndSvgOfABin) {
  HttpResponse png = Get("/v1/jobs/" + done_ + "/bins/0.png", "width=300");
  ASSERT_EQ(png.status, 200) << png.body;
  EXPECT_EQ(png.content_type, "image/png");
  EXPECT_EQ(png.body.substr(0, 8), "\x89PNG\r\n\x1a\n");
  HttpResponse svg = Get("/v1/jobs/" + done_ + "/bins/0.svg", "step=1");
  ASSERT_EQ(svg.status, 200) << svg.body;
  EXPECT_EQ(svg.content_type, "image/svg+xml");
  EXPECT_NE(svg.body.find("PO-3, bin 0 (1 bin): 1 of 2 placements"), std::string::npos);
}

TEST_F(BinPictureTest, EtagPerPictureAnd304) {
  HttpResponse a = Get("/v1/jobs/" + done_ + "/bins/0.png");
  HttpResponse b = Get("/v1/jobs/" + done_ + "/bins/0.png", "step=1");
  const std::string* etag_a = FindHeader(a.headers, "ETag");
  const std::string* etag_b = FindHeader(b.headers, "ETag");
  ASSERT_TRUE(etag_a && etag_b);
  EXPECT_NE(*etag_a, *etag_b);
  HttpResponse again = Get("/v1/jobs/" + done_ + "/bins/0.png", "", *etag_a);
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
}

TEST_F(BinPictureTest, Refusals) {
  const std::string base = "/v1/jobs/" + done_ + "/bins/";
  struct Case {
    std::string path, query;
    int status;
    std::string in_body;
  };
  const Case cases[] = {
      {base + "x.png", "", 400, "/path/k"},
      {base + "-1.png", "", 400, "/path/k"},
      {base + "1.png", "", 404, "has 1 bin, no bin 1"},
      {"/v1/jobs/jnope/bins/0.png", "", 404, "no job"},
      {"/v1/jobs/" + queued_ + "/bins/0.svg", "", 409, "no-plan"},
      {base + "0.png", "step=3", 400, "must be from 0 to 2"},
      {base + "0.png", "step=-1", 400, "/query/step"},
      {base + "0.png", "step=", 400, "/query/step"},
      {base + "0.png", "step=1&step=2", 400, "at most once"},
      {base + "0.png", "width=63", 400, "from 64 to 4096"},
      {base + "0.svg", "width=4097", 400, "/query/width"},
      {base + "0.svg", "width=%zz", 400, "bad % escape"},
  };
  for (const Case& c : cases) {
    HttpResponse res = Get(c.path, c.query);
    EXPECT_EQ(res.status, c.status) << c.path << "?" << c.query << ": " << res.body;
    EXPECT_EQ(res.content_type, "application/problem+json") << c.path;
    EXPECT_NE(res.body.find(c.in_body), std::string::npos)
        << c.path << "?" << c.query << ": " << res.body;
  }
  EXPECT_EQ(Get(base + "0.png", "step=0&width=64&other=1").status, 200);
}

// While other pictures hold the whole budget of plan text, a picture waits its turn (503).
TEST_F(BinPictureTest, BusyWhileOtherPicturesHoldThePlanBudget) {
  const std::string path = "/v1/jobs/" + done_ + "/bins/0.svg";
  {
    PlanBytesSlot others(kMaxPlanBytesInFlight);
    ASSERT_TRUE(others.held());
    HttpResponse busy = Get(path);
    EXPECT_EQ(busy.status, 503) << busy.body;
    EXPECT_NE(FindHeader(busy.headers, "Retry-After"), nullptr);
    PlanBytesSlot second(1);
    EXPECT_FALSE(second.held());
  }
  EXPECT_EQ(Get(path).status, 200);
  PlanBytesSlot alone(kMaxPlanBytesInFlight * 2);  // one picture is always let through
  EXPECT_TRUE(alone.held());
}

}  // namespace
}  // namespace jp::service
