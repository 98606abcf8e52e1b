// The cell and execution handlers against the in-memory stores (no sockets): cells created,
// read and listed; executions queued for a succeeded pack job with a stored, reference or
// inline cell; the execution document; observations (live only, awaited only, replays,
// conflicts); every problem with its status and pointer; trajectory lines. The stream itself
// and the worker's side run end to end in tests/e2e/test_executor.py. Covers handlers_cells.cpp
// and handlers_executions.cpp.
#include "service/http/handlers_executions.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/pack_order.h"
#include "service/http/handlers_cells.h"
#include "service/store/memory_cell_store.h"
#include "service/store/memory_job_store.h"

namespace jp::service {
namespace {

using nlohmann::json;

constexpr std::int64_t kT0 = 1'700'000'000'000;

const std::string kOrder = R"({"order_id": "PAL-1", "bin": {"size": [1200, 800, 1000]},
  "items": [{"sku": "CARTON", "size": [400, 300, 200], "quantity": 2}]})";

HttpRequest Post(const json& body) {
  HttpRequest r;
  r.method = "POST";
  r.headers = {{"Content-Type", "application/json"}};
  r.body = body.dump();
  return r;
}

json Body(const HttpResponse& res) { return json::parse(res.body); }

std::string Pointer(const HttpResponse& res) {
  json doc = Body(res);
  if (!doc.contains("errors") || doc["errors"].empty()) return "";
  return doc["errors"][0]["pointer"].get<std::string>();
}

std::string Slug(const HttpResponse& res) {
  const std::string type = Body(res)["type"].get<std::string>();
  return type.substr(type.rfind(':') + 1);
}

class ExecutionHandlersTest : public ::testing::Test {
 protected:
  ExecutionHandlersTest() {
    ctx_.store = &jobs_;
    ctx_.config = &config_;
    ctx_.cells = &cells_;
  }

  // A succeeded pack job (its worker "wp").
  std::string PlanJob() {
    NewJob j;
    j.order_json = kOrder;
    j.order_id = "PAL-1";  // as the orders handler stores it
    j.now_ms = kT0;
    const std::string id = jobs_.Create(j, 0)->job.id;
    EXPECT_TRUE(jobs_.ClaimNext("wp", 10'000, kT0)->has_value());
    Result<std::string> plan = api::PackOrder(kOrder, {});
    EXPECT_TRUE(jobs_.Finish(id, "wp", JobStatus::kSucceeded, *plan, "", kT0).ok());
    return id;
  }
  std::string Cell() {
    HttpResponse res = HandleCreateCell(ctx_, Post({{"reference", "kr120r2500pro"}}));
    EXPECT_EQ(res.status, 201) << res.body;
    return Body(res)["id"];
  }
  HttpResponse CreateExecution(const std::string& plan_job, const json& body) {
    HttpResponse out;
    HandleCreateExecution(ctx_, Post(body), plan_job, [&](HttpResponse r) { out = std::move(r); });
    return out;
  }

  ServerConfig config_;
  MemoryJobStore jobs_;
  MemoryCellStore cells_;
  HandlerContext ctx_;
};

TEST_F(ExecutionHandlersTest, CellsAreCreatedReadAndListed) {
  HttpResponse made = HandleCreateCell(
      ctx_, Post({{"reference", "kr150r3100-2"}, {"name", "line 2"}, {"rate_hz", 500}}));
  ASSERT_EQ(made.status, 201) << made.body;
  const json cell = Body(made);
  const std::string id = cell["id"];
  bool located = false;
  for (const auto& [name, value] : made.headers)
    located |= name == "Location" && value == "/v1/cells/" + id;
  EXPECT_TRUE(located);
  EXPECT_EQ(cell["cell"]["name"], "line 2");
  EXPECT_EQ(cell["cell"]["rate_hz"], 500);
  EXPECT_DOUBLE_EQ(cell["cell"]["kinematics"]["c3"].get<double>(), 1.42);
  EXPECT_EQ(cell["offset"]["executions"], 0);
  EXPECT_TRUE(cell["offset"]["updated_at"].is_null());
  HttpResponse got = HandleGetCell(ctx_, id);
  EXPECT_EQ(got.status, 200);
  EXPECT_EQ(Body(got), cell);
  EXPECT_EQ(HandleGetCell(ctx_, "cnope").status, 404);

  HttpRequest list;
  list.query = "limit=1";
  Cell();
  HttpResponse page = HandleListCells(ctx_, list);
  ASSERT_EQ(page.status, 200);
  EXPECT_EQ(Body(page)["cells"].size(), 1u);
  EXPECT_TRUE(Body(page)["next_page_token"].is_string());
  list.query = "limit=0";
  EXPECT_EQ(Pointer(HandleListCells(ctx_, list)), "/query/limit");
}

// DELETE /v1/cells/{id}: 409 while an execution of the cell is queued or running, 204 once it
// has finished, then 404; other cells stay.
TEST_F(ExecutionHandlersTest, ACellIsDeletedOnceNoExecutionUsesIt) {
  const std::string plan = PlanJob();
  const std::string cell = Cell();
  const std::string other = Cell();
  HttpResponse res = CreateExecution(plan, {{"cell", cell}, {"mode", "simulate"}});
  ASSERT_EQ(res.status, 202) << res.body;
  const std::string execution = Body(res)["id"];
  HttpResponse queued = HandleDeleteCell(ctx_, cell);
  EXPECT_EQ(queued.status, 409) << queued.body;
  EXPECT_EQ(Slug(queued), "cell-in-use");
  EXPECT_NE(queued.body.find(execution), std::string::npos);
  ASSERT_TRUE(jobs_.ClaimNext("we", 10'000, kT0)->has_value());
  EXPECT_EQ(HandleDeleteCell(ctx_, cell).status, 409);  // running
  ASSERT_TRUE(jobs_.Finish(execution, "we", JobStatus::kSucceeded, "{}", "", kT0).ok());
  HttpResponse deleted = HandleDeleteCell(ctx_, cell);
  EXPECT_EQ(deleted.status, 204) << deleted.body;
  EXPECT_TRUE(deleted.body.empty());
  EXPECT_EQ(HandleGetCell(ctx_, cell).status, 404);
  EXPECT_EQ(HandleDeleteCell(ctx_, cell).status, 404);
  EXPECT_EQ(HandleGetCell(ctx_, other).status, 200);
  // An execution of another cell does not hold this one.
  ASSERT_EQ(CreateExecution(plan, {{"cell", "kr120r2500pro"}, {"mode", "simulate"}}).status, 202);
  EXPECT_EQ(HandleDeleteCell(ctx_, other).status, 204);
}

TEST_F(ExecutionHandlersTest, BadCellsAreNamed) {
  HttpResponse res = HandleCreateCell(
      ctx_, Post({{"reference", "kr120r2500pro"}, {"limits", {{"upper_deg", {1, 2, 3}}}}}));
  EXPECT_EQ(res.status, 422);
  EXPECT_EQ(Pointer(res), "/limits/upper_deg");
  HttpRequest text = Post(json::object());
  text.body = "{";
  EXPECT_EQ(HandleCreateCell(ctx_, text).status, 400);
  text.headers = {{"Content-Type", "text/plain"}};
  EXPECT_EQ(HandleCreateCell(ctx_, text).status, 415);
}

TEST_F(ExecutionHandlersTest, AnExecutionIsAQueuedExecuteJob) {
  const std::string plan = PlanJob();
  const std::string cell = Cell();
  HttpResponse res = CreateExecution(plan, {{"cell", cell}, {"mode", "live"}});
  ASSERT_EQ(res.status, 202) << res.body;
  const json ex = Body(res);
  EXPECT_EQ(ex["kind"], "execute");
  EXPECT_EQ(ex["status"], "queued");
  EXPECT_EQ(ex["plan_job"], plan);
  EXPECT_EQ(ex["cell"], cell);
  EXPECT_EQ(ex["mode"], "live");
  EXPECT_EQ(ex["order_id"], "PAL-1");
  EXPECT_EQ(ex["progress"]["total"], 2);
  Result<Job> job = jobs_.Get(ex["id"]);
  ASSERT_TRUE(job.ok());
  EXPECT_EQ(job->kind, JobKind::kExecute);

  HttpRequest get;
  HttpResponse doc = HandleGetExecution(ctx_, get, ex["id"]);
  EXPECT_EQ(doc.status, 200);
  EXPECT_EQ(Body(doc)["mode"], "live");
  EXPECT_EQ(HandleGetExecution(ctx_, get, plan).status, 404);  // a pack job is no execution

  // A reference cell by name, and an inline document.
  HttpResponse ref = CreateExecution(plan, {{"cell", "kr150r3100-2"}});
  ASSERT_EQ(ref.status, 202) << ref.body;
  EXPECT_EQ(Body(ref)["cell"], "kr150r3100-2");
  EXPECT_EQ(Body(ref)["mode"], "simulate");
  HttpResponse inline_cell =
      CreateExecution(plan, {{"cell", {{"reference", "kr120r2500pro"}, {"safe_height", 0.4}}}});
  EXPECT_EQ(inline_cell.status, 202) << inline_cell.body;

  // Cancel and delete go through the job routes.
  HttpResponse canceled = HandleCancelExecution(ctx_, Body(ref)["id"]);
  EXPECT_EQ(canceled.status, 200);
  EXPECT_EQ(Body(canceled)["status"], "canceled");
  EXPECT_EQ(HandleCancelExecution(ctx_, Body(ref)["id"]).status, 409);
  EXPECT_EQ(HandleDeleteExecution(ctx_, Body(ref)["id"]).status, 204);
  EXPECT_EQ(HandleDeleteExecution(ctx_, plan).status, 404);
}

TEST_F(ExecutionHandlersTest, ProblemsNameTheirCause) {
  const std::string plan = PlanJob();
  const std::string cell = Cell();
  HttpResponse r = CreateExecution("jnope", {{"cell", cell}});
  EXPECT_EQ(r.status, 404);
  r = CreateExecution(plan, json::object());
  EXPECT_EQ(r.status, 422);
  EXPECT_EQ(Pointer(r), "/cell");
  r = CreateExecution(plan, {{"cell", "cnope"}});
  EXPECT_EQ(Pointer(r), "/cell");
  r = CreateExecution(plan, {{"cell", 7}});
  EXPECT_EQ(Pointer(r), "/cell");
  r = CreateExecution(plan, {{"cell", cell}, {"mode", "dance"}});
  EXPECT_EQ(Pointer(r), "/mode");
  r = CreateExecution(plan, {{"cell", cell}, {"options", {{"seed", "x"}}}});
  EXPECT_EQ(Pointer(r), "/options/seed");
  r = CreateExecution(plan, {{"cell", {{"reference", "kr120r2500pro"}, {"rate_hz", 1}}}});
  EXPECT_EQ(Pointer(r), "/cell/rate_hz");

  // A job that is not a succeeded pack job has no plan to execute.
  NewJob queued;
  queued.order_json = kOrder;
  queued.now_ms = kT0;
  const std::string waiting = jobs_.Create(queued, 0)->job.id;
  r = CreateExecution(waiting, {{"cell", cell}});
  EXPECT_EQ(r.status, 409);
  EXPECT_EQ(Slug(r), "no-plan");
}

std::string HeaderOf(const HttpResponse& res, const std::string& name) {
  for (const auto& [n, v] : res.headers) {
    if (n == name) return v;
  }
  return "";
}

// Idempotency-Key on observations: the first 2xx answer again for the same key and body, also
// once the execution has finished (where a fresh post is 409); another body is 422; a problem
// is not kept, so the same key succeeds once the attempt is awaited.
TEST_F(ExecutionHandlersTest, AnObservationsIdempotencyKeyReplaysItsFirstAnswer) {
  const std::string plan = PlanJob();
  const std::string live = Body(CreateExecution(plan, {{"cell", Cell()}, {"mode", "live"}}))["id"];
  const json obs = {
      {"step", 0}, {"attempt", 0}, {"pose", {{"x", 0.2}, {"y", 0.15}, {"z", 0}, {"yaw_deg", 0.5}}}};
  auto post = [&](const json& body, const std::string& key) {
    HttpRequest r = Post(body);
    r.headers.push_back({"Idempotency-Key", key});
    return HandlePostObservation(ctx_, r, live);
  };
  ASSERT_TRUE(jobs_.ClaimNext("we", 10'000, kT0)->has_value());
  EXPECT_EQ(Slug(post(obs, "obs-0")), "not-awaited");  // not kept
  ASSERT_TRUE(cells_.Await({live, 0, 0, 0}, kT0).ok());
  const HttpResponse first = post(obs, "obs-0");
  ASSERT_EQ(first.status, 202) << first.body;
  EXPECT_EQ(HeaderOf(first, "Idempotency-Replayed"), "");
  ASSERT_TRUE(jobs_.Finish(live, "we", JobStatus::kSucceeded, "{}", "", kT0).ok());
  EXPECT_EQ(Slug(HandlePostObservation(ctx_, Post(obs), live)), "not-awaited");
  const HttpResponse again = post(obs, "obs-0");
  EXPECT_EQ(again.status, 202);
  EXPECT_EQ(again.body, first.body);
  EXPECT_EQ(HeaderOf(again, "Idempotency-Replayed"), "true");
  json other = obs;
  other["pose"]["x"] = 0.3;
  const HttpResponse reused = post(other, "obs-0");
  EXPECT_EQ(reused.status, 422);
  EXPECT_EQ(Slug(reused), "idempotency-key-reuse");
  EXPECT_EQ(post(obs, std::string(256, 'k')).status, 400);
  // Kept in the store, per execution: another execution's key space is its own.
  Result<std::optional<ObservationAnswer>> kept = cells_.KeptObservationAnswer(live, "obs-0");
  ASSERT_TRUE(kept.ok() && kept->has_value());
  EXPECT_EQ((*kept)->status, 202);
  EXPECT_FALSE(cells_.KeptObservationAnswer("jother", "obs-0")->has_value());
}

TEST_F(ExecutionHandlersTest, ObservationsAreForAwaitedAttemptsOfLiveExecutions) {
  const std::string plan = PlanJob();
  const std::string cell = Cell();
  const std::string live = Body(CreateExecution(plan, {{"cell", cell}, {"mode", "live"}}))["id"];
  const std::string sim = Body(CreateExecution(plan, {{"cell", cell}}))["id"];
  const json obs = {
      {"step", 0}, {"attempt", 0}, {"pose", {{"x", 0.2}, {"y", 0.15}, {"z", 0}, {"yaw_deg", 0.5}}}};

  HttpResponse r = HandlePostObservation(ctx_, Post(obs), sim);
  EXPECT_EQ(r.status, 409);
  EXPECT_EQ(Slug(r), "not-live");
  r = HandlePostObservation(ctx_, Post(obs), "jnope");
  EXPECT_EQ(r.status, 404);
  r = HandlePostObservation(ctx_, Post(obs), live);  // queued: nothing awaited
  EXPECT_EQ(Slug(r), "not-awaited");

  // The worker claims it and awaits step 0.
  ASSERT_TRUE(jobs_.ClaimNext("we", 10'000, kT0)->has_value());
  ASSERT_TRUE(cells_.Await({live, 0, 0, 0}, kT0).ok());
  json wrong = obs;
  wrong["step"] = 1;
  r = HandlePostObservation(ctx_, Post(wrong), live);
  EXPECT_EQ(r.status, 409);
  EXPECT_NE(Body(r)["detail"].get<std::string>().find("awaits bin 0 step 0 attempt 0"),
            std::string::npos);
  r = HandlePostObservation(ctx_, Post(obs), live);
  ASSERT_EQ(r.status, 202) << r.body;
  EXPECT_DOUBLE_EQ(Body(r)["pose"]["yaw_deg"].get<double>(), 0.5);
  EXPECT_EQ(HandlePostObservation(ctx_, Post(obs), live).status, 200);  // replayed
  json other = obs;
  other["pose"]["x"] = 0.3;
  r = HandlePostObservation(ctx_, Post(other), live);
  EXPECT_EQ(Slug(r), "observation-conflict");
  Result<std::string> stored = cells_.WaitObservation(
      {live, 0, 0, 0}, std::chrono::steady_clock::now(), std::chrono::milliseconds(1), {});
  ASSERT_TRUE(stored.ok());
  EXPECT_EQ(json::parse(*stored)["x"], 0.2);

  // Not seen: "pose": null.
  ASSERT_TRUE(cells_.Await({live, 0, 1, 0}, kT0).ok());
  r = HandlePostObservation(ctx_, Post({{"step", 1}, {"attempt", 0}, {"pose", nullptr}}), live);
  EXPECT_EQ(r.status, 202) << r.body;
  EXPECT_TRUE(Body(r)["pose"].is_null());

  r = HandlePostObservation(ctx_, Post({{"step", -1}, {"pose", {{"x", 500}}}}), live);
  EXPECT_EQ(r.status, 422);
  std::vector<std::string> pointers;
  const json problem = Body(r);
  for (const json& e : problem["errors"]) pointers.push_back(e["pointer"].get<std::string>());
  for (const char* p : {"/step", "/attempt", "/pose/x", "/pose/y"}) {
    EXPECT_NE(std::find(pointers.begin(), pointers.end(), p), pointers.end()) << p;
  }
}

TEST(TrajectoryLineTest, SeqAndTypeComeFirst) {
  EXPECT_EQ(TrajectoryLine({7, "placed", R"({"bin":0})", 0}),
            R"({"seq":7,"type":"placed","bin":0})");
  EXPECT_EQ(TrajectoryLine({8, "done", "{}", 0}), R"({"seq":8,"type":"done"})");
}

}  // namespace
}  // namespace jp::service
