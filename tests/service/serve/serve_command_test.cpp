// `jampacker serve` flags: the documented defaults, both flag forms, and refusals.
#include "service/serve/serve_command.h"

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(ServeFlags, DefaultsMatchTheContract) {
  bool help = true;
  Result<ServerConfig> c = ParseServeFlags({}, &help);
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(help);
  EXPECT_EQ(c->host, "127.0.0.1");
  EXPECT_EQ(c->port, 8080);
  EXPECT_EQ(c->db, "./jampacker.db");
  EXPECT_EQ(c->store, "sqlite");
  EXPECT_EQ(c->io_threads, 2);
  EXPECT_EQ(c->max_body_bytes, 8388608);
  EXPECT_EQ(c->max_units, 200000);
  EXPECT_EQ(c->header_timeout_ms, 10000);
  EXPECT_EQ(c->read_timeout_ms, 30000);
  EXPECT_EQ(c->max_connections, 1024);
  EXPECT_EQ(c->max_connections_per_client, 128);
  EXPECT_EQ(c->job_time_budget_ms, 60000);
  EXPECT_EQ(c->max_queue, 10000);
  EXPECT_EQ(c->grace_ms, 10000);
  EXPECT_EQ(c->sse_heartbeat_ms, 15000);
}

TEST(ServeFlags, ParsesBothForms) {
  bool help = false;
  Result<ServerConfig> c =
      ParseServeFlags({"--port", "0", "--store=memory", "--workers", "3", "--max-body-bytes=1024",
                       "--max-connections-per-client", "7"},
                      &help);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->max_connections_per_client, 7);
  EXPECT_EQ(c->port, 0);
  EXPECT_EQ(c->store, "memory");
  EXPECT_EQ(c->workers, 3);
  EXPECT_EQ(c->max_body_bytes, 1024);
  ASSERT_TRUE(ParseServeFlags({"--port", "1", "--help"}, &help).ok());
  EXPECT_TRUE(help);
}

TEST(ServeFlags, KeysAreOffByDefaultAndTheRateLimitHasItsDocumentedDefaults) {
  bool help = false;
  Result<ServerConfig> c = ParseServeFlags({}, &help);
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(c->require_keys);
  EXPECT_EQ(c->host, "127.0.0.1") << "without keys, loopback only";
  EXPECT_EQ(c->rate_limit_rps, 50);
  EXPECT_EQ(c->rate_limit_burst, 100);
  c = ParseServeFlags({"--require-keys", "--rate-limit-rps", "0", "--rate-limit-burst=7"}, &help);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_TRUE(c->require_keys);
  EXPECT_EQ(c->rate_limit_rps, 0);
  EXPECT_EQ(c->rate_limit_burst, 7);
  EXPECT_FALSE(ParseServeFlags({"--rate-limit-rps", "-1"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--rate-limit-burst", "0"}, &help).ok());
  Result<ServerConfig> memory = ParseServeFlags({"--require-keys", "--store", "memory"}, &help);
  EXPECT_EQ(memory.status().code(), StatusCode::kInvalidArgument) << "no key could exist";
}

TEST(ServeFlags, PostgresTakesAUrlAsItsDatabase) {
  bool help = false;
  Result<ServerConfig> c = ParseServeFlags(
      {"--store", "postgres", "--db", "postgresql://jampacker@db.example/jampacker"}, &help);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->store, "postgres");
  EXPECT_EQ(c->db, "postgresql://jampacker@db.example/jampacker");
}

// The callback flags (README "Callbacks"): their defaults, the value-less switch, and bounds.
TEST(ServeFlags, CallbackFlags) {
  bool help = false;
  Result<ServerConfig> defaults = ParseServeFlags({}, &help);
  ASSERT_TRUE(defaults.ok());
  EXPECT_FALSE(defaults->allow_private_callbacks);
  EXPECT_EQ(defaults->callback_secret_file, "");
  EXPECT_EQ(defaults->callback_retry_initial_ms, 1000);
  EXPECT_EQ(defaults->callback_retry_window_ms, 3'600'000);
  EXPECT_EQ(defaults->callback_timeout_ms, 10'000);
  Result<ServerConfig> c = ParseServeFlags(
      {"--allow-private-callbacks", "--callback-secret-file", "/s", "--callback-retry-initial-ms",
       "50", "--callback-retry-window-ms=0", "--callback-timeout-ms", "700"},
      &help);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_TRUE(c->allow_private_callbacks);
  EXPECT_EQ(c->callback_secret_file, "/s");
  EXPECT_EQ(c->callback_retry_initial_ms, 50);
  EXPECT_EQ(c->callback_retry_window_ms, 0);
  EXPECT_EQ(c->callback_timeout_ms, 700);
  EXPECT_FALSE(ParseServeFlags({"--callback-retry-initial-ms", "0"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--callback-timeout-ms", "0"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--callback-secret-file", ""}, &help).ok());
}

// The GET cache's bound and the I/O threads' nice (docs/benchmarks.md "Issue 12").
TEST(ServeFlags, ThroughputFlags) {
  bool help = false;
  Result<ServerConfig> defaults = ParseServeFlags({}, &help);
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(defaults->job_cache_bytes, 64 << 20);
  EXPECT_EQ(defaults->io_nice, -10);
  Result<ServerConfig> c = ParseServeFlags({"--job-cache-bytes", "0", "--io-nice", "-3"}, &help);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->job_cache_bytes, 0);
  EXPECT_EQ(c->io_nice, -3);
  EXPECT_EQ(ParseServeFlags({"--io-nice=0"}, &help)->io_nice, 0);
  EXPECT_FALSE(ParseServeFlags({"--io-nice", "5"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--io-nice=-21"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--io-nice", "-"}, &help).ok());
}

TEST(ServeFlags, RejectsBadFlags) {
  bool help = false;
  EXPECT_FALSE(ParseServeFlags({"--nope"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--port"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--port", "70000"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--port", "-1"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--workers", "0"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--store", "mysql"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"serve"}, &help).ok());
  EXPECT_FALSE(ParseServeFlags({"--max-connections-per-client", "0"}, &help).ok());
}

}  // namespace
}  // namespace jp::service
