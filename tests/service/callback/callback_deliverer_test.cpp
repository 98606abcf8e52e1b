// The deliverer against the in-memory store, without a receiver: the checks it makes before
// connecting (the target's addresses, again at delivery time) and what it records when no
// answer comes. The exchange with a real receiver is tests/e2e/test_callbacks.py.
#include "service/callback/callback_deliverer.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "service/store/memory_job_store.h"

namespace jp::service {
namespace {

// A finished job with `url` as its callback, made through the store as POST would.
std::string FinishedJob(JobStore& store, const std::string& url) {
  NewJob job;
  job.order_json = "{}";
  job.callback_url = url;
  job.now_ms = RealEnv().NowMs();
  std::string id = store.Create(job, 0)->job.id;
  EXPECT_TRUE(store.RequestCancel(id, RealEnv().NowMs()).ok());
  return id;
}

// The job's callback events once there are `count`, waiting up to 20 s.
std::vector<nlohmann::json> WaitForCallbackEvents(JobStore& store, const std::string& id,
                                                  std::size_t count) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  for (;;) {
    std::vector<nlohmann::json> out;
    Result<std::vector<JobEvent>> events = store.ReadEvents(id, 0, kMaxEventPage);
    EXPECT_TRUE(events.ok()) << events.status().ToString();
    for (const JobEvent& e : events.ok() ? *events : std::vector<JobEvent>{}) {
      if (e.type == "callback") out.push_back(nlohmann::json::parse(e.payload));
    }
    if (out.size() >= count || std::chrono::steady_clock::now() > deadline) return out;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// A loopback port nothing listens on (bound, then closed).
int ClosedPort() {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

CallbackOptions FastOptions(bool allow_private) {
  CallbackOptions options;
  options.secret = std::string(32, 's');
  options.retry.initial_ms = 20;
  options.retry.window_ms = 60'000;
  options.timeout = std::chrono::milliseconds(2000);
  options.allow_private = allow_private;
  options.poll_interval = std::chrono::milliseconds(5);
  return options;
}

// The address check runs at delivery too (a name may resolve elsewhere by then): a loopback
// target is refused without connecting, recorded, and retried on the backoff schedule.
TEST(CallbackDeliverer, RefusesPrivateTargetsAtDeliveryAndRetries) {
  MemoryJobStore store;
  const std::string id = FinishedJob(store, "http://localhost:" + std::to_string(ClosedPort()));
  CallbackDeliverer deliverer(store, FastOptions(false));
  deliverer.Start();
  std::vector<nlohmann::json> events = WaitForCallbackEvents(store, id, 2);
  deliverer.Stop();
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events[0]["attempt"], 1);
  EXPECT_EQ(events[1]["attempt"], 2);
  EXPECT_TRUE(events[0]["status"].is_null());
  EXPECT_NE(events[0]["error"].get<std::string>().find("loopback"), std::string::npos)
      << events[0].dump();
  EXPECT_FALSE(events[0]["delivered"].get<bool>());
  EXPECT_TRUE(events[0]["next_retry_at"].is_string());
}

// Allowed, but nobody listens: a connection error, recorded; once the window is over the
// delivery ends (next_retry_at null) and no attempt follows.
TEST(CallbackDeliverer, RecordsConnectionErrorsAndGivesUpAfterTheWindow) {
  MemoryJobStore store;
  const std::string id =
      FinishedJob(store, "http://127.0.0.1:" + std::to_string(ClosedPort()) + "/hook");
  CallbackOptions options = FastOptions(true);
  options.retry.window_ms = 0;  // one attempt only
  CallbackDeliverer deliverer(store, options);
  deliverer.Start();
  std::vector<nlohmann::json> events = WaitForCallbackEvents(store, id, 1);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NE(events[0]["error"].get<std::string>().find("connect"), std::string::npos)
      << events[0].dump();
  EXPECT_TRUE(events[0]["next_retry_at"].is_null());
  // Ended: no claim is left for anyone.
  EXPECT_FALSE(store.ClaimCallback("other", 1000, RealEnv().NowMs() + 3'600'000)->has_value());
  deliverer.Stop();
}

TEST(CallbackEventPayload, CarriesTheAttemptItsOutcomeAndTheNextTry) {
  EXPECT_EQ(
      CallbackEventPayload(1, {500, "", false}, false, 1'700'000'000'000),
      R"({"attempt":1,"delivered":false,"next_retry_at":"2023-11-14T22:13:20.000Z","status":500})");
  EXPECT_EQ(
      CallbackEventPayload(3, {0, "timed out", false}, false, std::nullopt),
      R"({"attempt":3,"delivered":false,"error":"timed out","next_retry_at":null,"status":null})");
}

}  // namespace
}  // namespace jp::service
