#include "service/http/router.h"

#include <iterator>
#include <string>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(Router, MatchesEveryRoute) {
  struct Case {
    const char* method;
    const char* path;
    RouteId id;
  };
  const Case cases[] = {
      {"POST", "/v1/orders", RouteId::kCreateOrder},
      {"GET", "/v1/jobs", RouteId::kListJobs},
      {"GET", "/v1/jobs/j123", RouteId::kGetJob},
      {"DELETE", "/v1/jobs/j123", RouteId::kDeleteJob},
      {"POST", "/v1/jobs/j123/cancel", RouteId::kCancelJob},
      {"GET", "/v1/jobs/j123/events", RouteId::kJobEvents},
      {"GET", "/v1/jobs/j123/packlist.xml", RouteId::kGetPackList},
      {"GET", "/healthz", RouteId::kHealthz},
      {"GET", "/readyz", RouteId::kReadyz},
      {"GET", "/metrics", RouteId::kMetrics},
      {"GET", "/openapi.yaml", RouteId::kOpenApi},
      {"POST", "/v1/sessions", RouteId::kCreateSession},
      {"GET", "/v1/sessions/s123", RouteId::kGetSession},
      {"DELETE", "/v1/sessions/s123", RouteId::kDeleteSession},
      {"POST", "/v1/sessions/s123/arrivals", RouteId::kSessionArrival},
      {"POST", "/v1/sessions/s123/bins/close", RouteId::kCloseSessionBin},
      {"POST", "/v1/cells", RouteId::kCreateCell},
      {"GET", "/v1/cells", RouteId::kListCells},
      {"GET", "/v1/cells/c123", RouteId::kGetCell},
      {"DELETE", "/v1/cells/c123", RouteId::kDeleteCell},
      {"POST", "/v1/jobs/j123/executions", RouteId::kCreateExecution},
      {"GET", "/v1/executions/j123", RouteId::kGetExecution},
      {"DELETE", "/v1/executions/j123", RouteId::kDeleteExecution},
      {"POST", "/v1/executions/j123/cancel", RouteId::kCancelExecution},
      {"GET", "/v1/executions/j123/trajectory", RouteId::kExecutionTrajectory},
      {"POST", "/v1/executions/j123/observations", RouteId::kPostObservation},
      {"GET", "/v1/jobs/j123/bins/0.png", RouteId::kGetBinPng},
      {"GET", "/v1/jobs/j123/bins/0.svg", RouteId::kGetBinSvg},
      {"GET", "/viewer/", RouteId::kViewer},
  };
  // Every route id has a row here (kNone aside): a new route without a test fails this.
  EXPECT_EQ(static_cast<int>(std::size(cases)) + 1, kRouteCount);
  for (const Case& c : cases) {
    RouteMatch m = Route(c.method, c.path);
    EXPECT_EQ(m.id, c.id) << c.method << " " << c.path;
    EXPECT_EQ(m.error_status, 0) << c.path;
    EXPECT_EQ(m.label_route, c.id) << c.path;
  }
}

TEST(Router, ExtractsTheBinBeforeItsSuffix) {
  RouteMatch png = Route("GET", "/v1/jobs/j42/bins/12.png");
  EXPECT_EQ(png.id, RouteId::kGetBinPng);
  EXPECT_EQ(png.job_id, "j42");
  EXPECT_EQ(png.bin, "12");
  EXPECT_EQ(Route("HEAD", "/v1/jobs/j42/bins/x.svg").bin, "x");  // the handler says it is bad
  EXPECT_STREQ(RouteTemplate(png.label_route), "/v1/jobs/{id}/bins/{k}.png");
  EXPECT_EQ(Route("GET", "/v1/jobs/j42/bins/.png").error_status, 404);  // no k at all
  EXPECT_EQ(Route("GET", "/v1/jobs/j42/bins/0.gif").error_status, 404);
  EXPECT_EQ(Route("GET", "/v1/jobs/j42/bins/0").error_status, 404);
  EXPECT_EQ(Route("POST", "/v1/jobs/j42/bins/0.png").allow, "GET, HEAD");
}

TEST(Router, ExtractsTheJobId) {
  EXPECT_EQ(Route("GET", "/v1/jobs/jabc").job_id, "jabc");
  EXPECT_EQ(Route("POST", "/v1/jobs/j42/cancel").job_id, "j42");
  EXPECT_EQ(Route("GET", "/v1/jobs/j42/events").job_id, "j42");
  EXPECT_EQ(Route("GET", "/v1/jobs/j42/packlist.xml").job_id, "j42");
  EXPECT_EQ(Route("HEAD", "/v1/jobs/j42/packlist.xml").id, RouteId::kGetPackList);
  EXPECT_EQ(Route("POST", "/v1/jobs/j42/packlist.xml").allow, "GET, HEAD");
}

TEST(Router, SessionRoutes) {
  EXPECT_EQ(Route("POST", "/v1/sessions/sabc/arrivals").job_id, "sabc");
  EXPECT_EQ(Route("POST", "/v1/sessions/sabc/bins/close").job_id, "sabc");
  EXPECT_EQ(Route("GET", "/v1/sessions/s%41").job_id, "sA");
  EXPECT_EQ(std::string(RouteTemplate(RouteId::kSessionArrival)), "/v1/sessions/{id}/arrivals");
  EXPECT_EQ(std::string(RouteTemplate(Route("GET", "/v1/sessions/s9").label_route)),
            "/v1/sessions/{id}");
  RouteMatch wrong = Route("GET", "/v1/sessions/s1/arrivals");
  EXPECT_EQ(wrong.error_status, 405);
  EXPECT_EQ(wrong.allow, "POST");
  RouteMatch list = Route("GET", "/v1/sessions");
  EXPECT_EQ(list.error_status, 405);  // no listing: ids are capabilities
  EXPECT_EQ(list.allow, "POST");
  EXPECT_EQ(Route("POST", "/v1/sessions/s1/bins").error_status, 404);
  EXPECT_EQ(Route("PUT", "/v1/sessions/s1").allow, "GET, HEAD, DELETE");
}

TEST(Router, ViewerRoutes) {
  EXPECT_EQ(Route("GET", "/viewer").id, RouteId::kViewer);  // the handler redirects it
  EXPECT_EQ(Route("HEAD", "/viewer/").id, RouteId::kViewer);
  EXPECT_EQ(Route("GET", "/viewer/").job_id, "");
  EXPECT_EQ(Route("GET", "/viewer/viewer-0a1b.js").job_id, "viewer-0a1b.js");
  EXPECT_EQ(Route("GET", "/viewer/..%2F..%2Fetc").job_id, "../../etc");  // one segment: no lookup
  EXPECT_STREQ(RouteTemplate(Route("GET", "/viewer/x.js").label_route), "/viewer/");
  EXPECT_EQ(Route("POST", "/viewer/").allow, "GET, HEAD");
  for (const char* path : {"/viewer//", "/viewer/a/b", "/viewer/a/", "//viewer/", "/v1/jobs/j1/"}) {
    EXPECT_EQ(Route("GET", path).error_status, 404) << path;
  }
}

TEST(Router, LabelsAreTemplatesNotRawPaths) {
  EXPECT_STREQ(RouteTemplate(Route("GET", "/v1/jobs/jabc").label_route), "/v1/jobs/{id}");
  EXPECT_STREQ(RouteTemplate(Route("PUT", "/v1/jobs/jabc").label_route), "/v1/jobs/{id}");
  EXPECT_STREQ(RouteTemplate(Route("GET", "/v1/jobs/j/events").label_route),
               "/v1/jobs/{id}/events");
  EXPECT_STREQ(RouteTemplate(Route("GET", "/nope/123").label_route), "unmatched");
}

TEST(Router, UnknownPathsAre404) {
  for (const char* path : {"/", "", "v1/orders", "/v1", "/v1/orders/x", "/v1/jobs/",
                           "/v1/jobs//cancel", "/v1/jobs/j1/cancel/", "/v1/jobs/j1/other",
                           "/healthz/", "//healthz", "/HEALTHZ", "/v2/jobs"}) {
    RouteMatch m = Route("GET", path);
    EXPECT_EQ(m.id, RouteId::kNone) << path;
    EXPECT_EQ(m.error_status, 404) << path;
    EXPECT_TRUE(m.allow.empty()) << path;
  }
}

TEST(Router, WrongMethodIs405WithAllow) {
  RouteMatch m = Route("PUT", "/v1/jobs/j1");
  EXPECT_EQ(m.id, RouteId::kNone);
  EXPECT_EQ(m.error_status, 405);
  EXPECT_EQ(m.allow, "GET, HEAD, DELETE");

  EXPECT_EQ(Route("GET", "/v1/orders").allow, "POST");
  EXPECT_EQ(Route("HEAD", "/v1/orders").allow, "POST");
  EXPECT_EQ(Route("DELETE", "/v1/jobs").allow, "GET, HEAD");
  EXPECT_EQ(Route("GET", "/v1/jobs/j1/cancel").allow, "POST");
  EXPECT_EQ(Route("POST", "/metrics").allow, "GET, HEAD");
  for (const char* known : {"PUT", "PATCH", "OPTIONS", "TRACE", "CONNECT"}) {
    EXPECT_EQ(Route(known, "/healthz").error_status, 405) << known;
  }
}

TEST(Router, HeadMatchesWhereverGetDoes) {
  for (const char* path : {"/v1/jobs", "/v1/jobs/j1", "/v1/jobs/j1/events", "/healthz", "/readyz",
                           "/metrics", "/openapi.yaml"}) {
    RouteMatch head = Route("HEAD", path), get = Route("GET", path);
    EXPECT_EQ(head.id, get.id) << path;
    EXPECT_EQ(head.error_status, 0) << path;
    EXPECT_EQ(head.job_id, get.job_id) << path;
  }
  EXPECT_EQ(Route("HEAD", "/nope").error_status, 404);
}

TEST(Router, UnknownMethodsAre501) {
  for (const char* method : {"BREW", "PROPFIND", "get", "Get", "", "GET "}) {
    RouteMatch m = Route(method, "/healthz");
    EXPECT_EQ(m.id, RouteId::kNone) << method;
    EXPECT_EQ(m.error_status, 501) << method;
    EXPECT_EQ(Route(method, "/no/such/path").error_status, 501) << method;
  }
  EXPECT_TRUE(IsKnownMethod("PATCH"));
  EXPECT_FALSE(IsKnownMethod("patch"));                   // methods are case-sensitive
  EXPECT_EQ(ServedMethods(), "GET, HEAD, POST, DELETE");  // from the route table, for the 501
}

TEST(Router, PercentEncodedSegmentsAreDecodedBeforeMatching) {
  RouteMatch m = Route("GET", "/v1/jobs/%6Aabc");
  EXPECT_EQ(m.id, RouteId::kGetJob);
  EXPECT_EQ(m.job_id, "jabc");
  EXPECT_EQ(Route("GET", "/v1/%6Aobs").id, RouteId::kListJobs);
  EXPECT_EQ(Route("GET", "/%68ealthz").id, RouteId::kHealthz);
  EXPECT_EQ(Route("POST", "/v1/jobs/j%2B1/cancel").job_id, "j+1");
  EXPECT_EQ(Route("GET", "/v1/jobs/a+b").job_id, "a+b");  // '+' is not a space in a path
  // A decoded '/' stays inside its segment.
  m = Route("GET", "/v1/jobs/j1%2Fcancel");
  EXPECT_EQ(m.id, RouteId::kGetJob);
  EXPECT_EQ(m.job_id, "j1/cancel");
  EXPECT_EQ(Route("POST", "/v1/jobs/j1%2Fcancel").error_status, 405);
  EXPECT_EQ(Route("GET", "/v1%2Fjobs").error_status, 404);
  // Malformed escapes are a bad request.
  for (const char* path : {"/v1/jobs/%", "/v1/jobs/%6", "/v1/jobs/%zz", "/%g0ealthz"}) {
    EXPECT_EQ(Route("GET", path).error_status, 400) << path;
    EXPECT_EQ(Route("GET", path).id, RouteId::kNone) << path;
  }
}

}  // namespace
}  // namespace jp::service
