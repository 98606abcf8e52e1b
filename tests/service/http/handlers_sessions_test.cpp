// The session API's handlers against the in-memory stores: create, arrivals to a placement and
// to null, bin close, retries (Idempotency-Key, arrival index), the rebuild after a "restart"
// (a fresh LiveSessions on the same store), every problem, the open-session cap, and that the
// plan so far passes the independent checker.
#include "service/http/handlers_sessions.h"

#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "api/plan_verify.h"
#include "service/store/memory_job_store.h"
#include "service/store/memory_session_store.h"

namespace jp::service {
namespace {

using nlohmann::json;

// A 10 x 10 x 10 bin: two units of A (10 x 10 x 5, upright) fill it, B (4 x 4 x 4) fits.
json Catalogue(int a = 3, int b = 2) {
  return {{"order_id", "CELL-1"},
          {"units", "cm"},
          {"bin", {{"size", {10, 10, 10}}, {"max_weight", 100}}},
          {"items",
           {{{"sku", "A"},
             {"size", {10, 10, 5}},
             {"quantity", a},
             {"rotation", "upright"},
             {"weight", 1.5}},
            {{"sku", "B"}, {"size", {4, 4, 4}}, {"quantity", b}, {"weight", 0.5}}}}};
}

HttpRequest Post(const json& body, const std::string& key = "") {
  HttpRequest r;
  r.method = "POST";
  r.headers = {{"Content-Type", "application/json"}};
  if (!key.empty()) r.headers.emplace_back("Idempotency-Key", key);
  r.body = body.dump();
  return r;
}

json Body(const HttpResponse& res) { return json::parse(res.body); }

// The first field error's pointer of a problem response ("" when none).
std::string Pointer(const HttpResponse& res) {
  json doc = Body(res);
  if (!doc.contains("errors") || doc["errors"].empty()) return "";
  return doc["errors"][0]["pointer"].get<std::string>();
}

class SessionHandlersTest : public ::testing::Test {
 protected:
  SessionHandlersTest() {
    ctx_.store = &jobs_;
    ctx_.config = &config_;
    ctx_.sessions = &sessions_;
    ctx_.live_sessions = live_.get();
  }

  std::string Create(const json& body = Catalogue()) {
    HttpResponse res = HandleCreateSession(ctx_, Post(body));
    EXPECT_EQ(res.status, 201) << res.body;
    if (res.status != 201) return "";
    return Body(res)["id"].get<std::string>();
  }
  HttpResponse Arrive(const std::string& id, const json& body, const std::string& key = "") {
    return HandleSessionArrival(ctx_, Post(body, key), id);
  }
  json Placement(const std::string& id, const std::string& sku) {
    HttpResponse res = Arrive(id, {{"sku", sku}});
    EXPECT_EQ(res.status, 200) << res.body;
    return Body(res)["placement"];
  }
  HttpResponse CloseBin(const std::string& id, const json& body = json::object()) {
    return HandleCloseSessionBin(ctx_, Post(body), id);
  }
  json Get(const std::string& id) {
    HttpResponse res = HandleGetSession(ctx_, id);
    EXPECT_EQ(res.status, 200) << res.body;
    return Body(res);
  }
  // A server restart: the planners are gone, the store stays.
  void Restart() {
    live_ = std::make_unique<LiveSessions>();
    ctx_.live_sessions = live_.get();
  }
  void ExpectPlanPasses(const json& session, const json& order_doc = Catalogue()) {
    api::ValidationErrors errors;
    std::optional<api::Order> order = api::ParseOrder(order_doc, &errors);
    ASSERT_TRUE(order) << errors.Summary();
    api::PlanVerification v = api::VerifyPlan(*order, session["plan"]);
    ASSERT_TRUE(v.solution) << v.errors.Summary();
    EXPECT_TRUE(v.report.ok()) << session["plan"].dump();
  }

  ServerConfig config_;
  MemoryJobStore jobs_;
  MemorySessionStore sessions_;
  std::unique_ptr<LiveSessions> live_ = std::make_unique<LiveSessions>();
  HandlerContext ctx_;
};

TEST_F(SessionHandlersTest, CreateAnswers201WithTheIdAndAnEmptyPlan) {
  HttpResponse res = HandleCreateSession(ctx_, Post(Catalogue()));
  ASSERT_EQ(res.status, 201) << res.body;
  json doc = Body(res);
  const std::string id = doc["id"];
  EXPECT_EQ(id[0], 's');
  bool located = false;
  for (const auto& [name, value] : res.headers) {
    located = located || (name == "Location" && value == "/v1/sessions/" + id);
  }
  EXPECT_TRUE(located);
  EXPECT_EQ(doc["state"], "open");
  EXPECT_EQ(doc["remaining_units"], 5);
  EXPECT_EQ(doc["open_bin"], nullptr);
  EXPECT_EQ(doc["plan"]["planner"], "quasi-online");
  EXPECT_TRUE(doc["plan"]["bins"].empty());
}

TEST_F(SessionHandlersTest, ArrivalsArePlacedUntilTheBinIsFullThenNullUntilItCloses) {
  const std::string id = Create();
  json first = Placement(id, "A");
  EXPECT_EQ(first["bin"], 0);
  EXPECT_EQ(first["sequence"], 0);
  EXPECT_EQ(first["arrival"], 0);
  EXPECT_EQ(first["size"], json({10, 10, 5}));
  json second = Placement(id, "A");
  EXPECT_EQ(second["bin"], 0);
  EXPECT_EQ(second["sequence"], 1);
  EXPECT_EQ(second["position"][2], 5);  // on top of the first
  // The bin is full: no placement, and nothing is used up.
  HttpResponse full = Arrive(id, {{"sku", "B"}});
  ASSERT_EQ(full.status, 200) << full.body;
  EXPECT_EQ(Body(full)["placement"], nullptr);
  EXPECT_NE(Body(full)["reason"].get<std::string>().find("bins/close"), std::string::npos);
  EXPECT_EQ(Get(id)["remaining_units"], 3);
  ASSERT_EQ(CloseBin(id).status, 200);
  json third = Placement(id, "B");
  EXPECT_EQ(third["bin"], 1);
  EXPECT_EQ(third["sequence"], 0);
  EXPECT_EQ(third["arrival"], 2);
  json session = Get(id);
  EXPECT_EQ(session["plan"]["bins"].size(), 2u);
  EXPECT_EQ(session["open_bin"], 1);
  EXPECT_EQ(session["decisions"]["placements"], 3);
  ExpectPlanPasses(session);
}

TEST_F(SessionHandlersTest, TheLastUnitClosesTheSession) {
  const std::string id = Create(Catalogue(1, 1));
  Placement(id, "A");
  Placement(id, "B");
  json session = Get(id);
  EXPECT_EQ(session["state"], "closed");
  EXPECT_TRUE(session["plan"]["unpacked"].empty());
  ExpectPlanPasses(session, Catalogue(1, 1));
  HttpResponse late = Arrive(id, {{"sku", "A"}});
  EXPECT_EQ(late.status, 409);
  EXPECT_EQ(CloseBin(id).status, 409);
}

TEST_F(SessionHandlersTest, EndSessionClosesItForArrivals) {
  const std::string id = Create();
  Placement(id, "B");
  HttpResponse closed = CloseBin(id, {{"end_session", true}});
  ASSERT_EQ(closed.status, 200) << closed.body;
  EXPECT_EQ(Body(closed)["state"], "closed");
  HttpResponse late = Arrive(id, {{"sku", "A"}});
  EXPECT_EQ(late.status, 409);
  EXPECT_EQ(Body(late)["type"], "urn:jampacker:problem:session-closed");
  // Without an open bin, a plain close is a conflict; ending an open session without one works.
  const std::string other = Create();
  EXPECT_EQ(CloseBin(other).status, 409);
  EXPECT_EQ(CloseBin(other, {{"end_session", true}}).status, 200);
  EXPECT_EQ(Get(other)["state"], "closed");
}

TEST_F(SessionHandlersTest, ARetryWithTheSameKeyGetsTheSameAnswerAndPlacesNothing) {
  const std::string id = Create();
  HttpResponse a = Arrive(id, {{"sku", "B"}}, "cell-7-unit-1");
  HttpResponse again = Arrive(id, {{"sku", "B"}}, "cell-7-unit-1");
  ASSERT_EQ(again.status, 200);
  EXPECT_EQ(Body(a), Body(again));
  bool replayed = false;
  for (const auto& [name, value] : again.headers)
    replayed = replayed || name == "Idempotency-Replayed";
  EXPECT_TRUE(replayed);
  EXPECT_EQ(Get(id)["arrivals"], 1);
  HttpResponse other_sku = Arrive(id, {{"sku", "A"}}, "cell-7-unit-1");
  EXPECT_EQ(other_sku.status, 409);
  EXPECT_EQ(Pointer(other_sku), "/sku");
}

TEST_F(SessionHandlersTest, TheArrivalIndexMakesRetriesSafeWithoutAKey) {
  const std::string id = Create();
  HttpResponse first = Arrive(id, {{"sku", "A"}, {"arrival", 0}});
  ASSERT_EQ(first.status, 200);
  HttpResponse retry = Arrive(id, {{"sku", "A"}, {"arrival", 0}});
  EXPECT_EQ(Body(retry), Body(first));
  EXPECT_EQ(Get(id)["arrivals"], 1);
  HttpResponse ahead = Arrive(id, {{"sku", "A"}, {"arrival", 5}});
  EXPECT_EQ(ahead.status, 409);
  EXPECT_EQ(Pointer(ahead), "/arrival");
  HttpResponse wrong = Arrive(id, {{"sku", "B"}, {"arrival", 0}});
  EXPECT_EQ(wrong.status, 409);
  EXPECT_EQ(Body(Arrive(id, {{"sku", "B"}, {"arrival", 1}}))["placement"]["arrival"], 1);
}

TEST_F(SessionHandlersTest, ARestartReplaysTheLogAndTheNextArrivalContinues) {
  const std::string id = Create();
  Placement(id, "A");
  Placement(id, "A");
  ASSERT_EQ(CloseBin(id).status, 200);
  Placement(id, "B");
  json before = Get(id);
  Restart();
  json after = Get(id);
  EXPECT_EQ(after, before);
  // The rebuilt planner knows bin 1 holds a B at the origin: the next B goes beside or on it.
  json next = Placement(id, "B");
  EXPECT_EQ(next["bin"], 1);
  EXPECT_EQ(next["sequence"], 1);
  EXPECT_EQ(next["arrival"], 3);
  ExpectPlanPasses(Get(id));
  // A retry of an arrival answered before the restart is still recognised.
  EXPECT_EQ(Body(Arrive(id, {{"sku", "A"}, {"arrival", 0}}))["placement"]["position"],
            before["plan"]["bins"][0]["placements"][0]["position"]);
}

TEST_F(SessionHandlersTest, ConcurrentArrivalsAreSerialised) {
  json big = Catalogue(0, 0);
  big["bin"]["size"] = {40, 40, 40};
  big["items"] = {{{"sku", "B"}, {"size", {4, 4, 4}}, {"quantity", 16}, {"weight", 0.5}}};
  const std::string id = Create(big);
  std::vector<std::thread> threads;
  std::vector<int> status(16);
  for (int t = 0; t < 16; ++t) {
    threads.emplace_back([&, t] { status[t] = Arrive(id, {{"sku", "B"}}).status; });
  }
  for (std::thread& t : threads) t.join();
  for (int s : status) EXPECT_EQ(s, 200);
  json session = Get(id);
  EXPECT_EQ(session["arrivals"], 16);
  EXPECT_EQ(session["state"], "closed");
  std::set<std::string> positions;
  for (const json& p : session["plan"]["bins"][0]["placements"])
    positions.insert(p["position"].dump());
  EXPECT_EQ(positions.size(), 16u);
  api::ValidationErrors errors;
  std::optional<api::Order> order = api::ParseOrder(big, &errors);
  ASSERT_TRUE(order);
  EXPECT_TRUE(api::VerifyPlan(*order, session["plan"]).valid());
}

TEST_F(SessionHandlersTest, ArrivalProblemsNameTheField) {
  const std::string id = Create(Catalogue(1, 2));
  HttpResponse unknown = Arrive(id, {{"sku", "Z"}});
  EXPECT_EQ(unknown.status, 422);
  EXPECT_EQ(Pointer(unknown), "/sku");
  EXPECT_EQ(Arrive(id, json::object()).status, 422);
  EXPECT_EQ(Pointer(Arrive(id, {{"sku", 3}})), "/sku");
  EXPECT_EQ(Pointer(Arrive(id, {{"sku", "A"}, {"colour", "red"}})), "/colour");
  EXPECT_EQ(Pointer(Arrive(id, {{"sku", "A"}, {"arrival", -1}})), "/arrival");
  HttpResponse bad_next = Arrive(id, {{"sku", "A"}, {"lookahead", {"B", "Q"}}});
  EXPECT_EQ(bad_next.status, 422);
  EXPECT_EQ(Pointer(bad_next), "/lookahead/1");
  // Only two units of B remain: a third cannot be announced.
  EXPECT_EQ(Pointer(Arrive(id, {{"sku", "A"}, {"lookahead", {"B", "B", "B"}}})), "/lookahead/2");
  // A is announced after A: only one unit of A exists.
  EXPECT_EQ(Pointer(Arrive(id, {{"sku", "A"}, {"lookahead", {"A"}}})), "/lookahead/0");
  EXPECT_EQ(Pointer(Arrive(id, {{"sku", "A"},
                                {"lookahead", json::array({"B", "B", "B", "B", "B", "B", "B", "B",
                                                           "B", "B", "B"})}})),
            "/lookahead");
  EXPECT_EQ(Pointer(Arrive(id, {{"sku", "A"}, {"lookahead", "B"}})), "/lookahead");
  EXPECT_EQ(Get(id)["arrivals"], 0);  // none of those placed anything
  EXPECT_EQ(Arrive(id, {{"sku", "A"}, {"lookahead", {"B"}}}).status, 200);
  HttpResponse exhausted = Arrive(id, {{"sku", "A"}});
  EXPECT_EQ(exhausted.status, 409);
  EXPECT_EQ(Pointer(exhausted), "/sku");
  EXPECT_EQ(Body(exhausted)["type"], "urn:jampacker:problem:catalogue-exhausted");
  EXPECT_EQ(Arrive("s000", {{"sku", "A"}}).status, 404);
  EXPECT_EQ(HandleGetSession(ctx_, "s000").status, 404);
  HttpRequest text = Post({{"sku", "A"}});
  text.headers = {{"Content-Type", "text/plain"}};
  EXPECT_EQ(HandleSessionArrival(ctx_, text, id).status, 415);
  HttpRequest broken = Post({});
  broken.body = "{\"sku\":";
  EXPECT_EQ(HandleSessionArrival(ctx_, broken, id).status, 400);
  HttpRequest huge = Post({{"sku", std::string(kMaxArrivalBodyBytes, 'x')}});
  EXPECT_EQ(HandleSessionArrival(ctx_, huge, id).status, 413);
  HttpResponse bad_key = Arrive(id, {{"sku", "B"}}, std::string(256, 'k'));
  EXPECT_EQ(bad_key.status, 400);
  EXPECT_EQ(Pointer(bad_key), "/headers/Idempotency-Key");
  EXPECT_EQ(Pointer(CloseBin(id, {{"end_session", "yes"}})), "/end_session");
  EXPECT_EQ(Pointer(CloseBin(id, {{"now", true}})), "/now");
  EXPECT_EQ(Get(id)["arrivals"], 1);
}

TEST_F(SessionHandlersTest, CreationRefusesWhatNoArrivalCouldPlace) {
  json too_big = Catalogue();
  too_big["items"][1]["size"] = {11, 4, 4};
  too_big["items"][1]["rotation"] = "upright";
  HttpResponse big = HandleCreateSession(ctx_, Post(too_big));
  EXPECT_EQ(big.status, 422);
  EXPECT_EQ(Pointer(big), "/items/1/size");
  json heavy = Catalogue();
  heavy["items"][0]["weight"] = 101;
  EXPECT_EQ(Pointer(HandleCreateSession(ctx_, Post(heavy))), "/items/0/weight");
  json twice = Catalogue();
  twice["items"][1]["sku"] = "A";
  EXPECT_EQ(Pointer(HandleCreateSession(ctx_, Post(twice))), "/items/1/sku");
  json planner = Catalogue();
  planner["planner"] = "jampack";
  EXPECT_EQ(Pointer(HandleCreateSession(ctx_, Post(planner))), "/planner");
  planner["planner"] = "quasi-online";
  EXPECT_EQ(HandleCreateSession(ctx_, Post(planner)).status, 201);
  json bad = Catalogue();
  bad["items"][0]["size"] = {10, -1, 5};
  HttpResponse invalid = HandleCreateSession(ctx_, Post(bad));
  EXPECT_EQ(invalid.status, 422);
  EXPECT_EQ(Pointer(invalid), "/items/0/size/1");
  json many = Catalogue(config_.max_session_units, 1);
  EXPECT_EQ(HandleCreateSession(ctx_, Post(many)).status, 422);  // one over the arrival bound
}

TEST_F(SessionHandlersTest, TheOpenSessionCapAnswers503UntilOneCloses) {
  config_.max_sessions = 1;
  const std::string id = Create();
  HttpResponse full = HandleCreateSession(ctx_, Post(Catalogue()));
  EXPECT_EQ(full.status, 503);
  EXPECT_EQ(Body(full)["type"], "urn:jampacker:problem:sessions-full");
  ASSERT_EQ(HandleDeleteSession(ctx_, id).status, 204);
  EXPECT_EQ(HandleGetSession(ctx_, id).status, 404);
  EXPECT_EQ(HandleDeleteSession(ctx_, id).status, 404);
  EXPECT_EQ(HandleCreateSession(ctx_, Post(Catalogue())).status, 201);
}

}  // namespace
}  // namespace jp::service
