// Durable Create throughput of the SQLite job store (group commit) for 1, 8 and 32 concurrent
// callers. Usage: store_bench [dir] [seconds-per-row]; the database goes in `dir` (default /tmp)
// so it measures that disk's fsync.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "service/store/sqlite_job_store.h"

namespace {

using jp::service::NewJob;
using jp::service::SqliteJobStore;

void RemoveDb(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
}

int RunRow(const std::string& dir, int callers, double seconds) {
  const std::string path = dir + "/store_bench_" + std::to_string(callers) + ".db";
  RemoveDb(path);
  auto store = SqliteJobStore::Open(path);
  if (!store.ok()) {
    std::fprintf(stderr, "open %s: %s\n", path.c_str(), store.status().ToString().c_str());
    return 1;
  }
  // A realistic small order body (~300 bytes).
  std::string body = R"({"order_id":"PO-bench","bin":{"size":[1200,800,1000]},"items":[)";
  for (int i = 0; i < 5; ++i)
    body += R"({"sku":"S)" + std::to_string(i) + R"(","size":[300,200,150],"quantity":4},)";
  body.back() = ']';
  body += "}";

  std::atomic<bool> stop{false};
  std::atomic<long> creates{0}, errors{0};
  std::vector<std::thread> threads;
  auto start = std::chrono::steady_clock::now();
  for (int t = 0; t < callers; ++t) {
    threads.emplace_back([&] {
      while (!stop.load(std::memory_order_relaxed)) {
        NewJob job;
        job.order_json = body;
        job.order_id = "PO-bench";
        job.planner = "jampack";
        job.body_sha256 = "digest";
        job.total = 20;
        job.now_ms = 1'700'000'000'000;
        if ((*store)->Create(job, 0).ok()) ++creates;
        else ++errors;
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  stop = true;
  for (auto& th : threads) th.join();
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  long batches = (*store)->write_batches();
  std::printf("| %7d | %10.0f | %9.1f | %6ld |\n", callers, creates / elapsed,
              batches ? static_cast<double>(creates) / batches : 0.0, errors.load());
  store.value().reset();
  RemoveDb(path);
  return errors ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "/tmp";
  const double seconds = argc > 2 ? std::stod(argv[2]) : 3.0;
  std::printf("Durable SqliteJobStore::Create (WAL, synchronous=FULL) in %s, %.1f s per row\n\n",
              dir.c_str(), seconds);
  std::printf(
      "| callers | creates/s  | per batch | errors "
      "|\n|--------:|-----------:|----------:|-------:|\n");
  int rc = 0;
  for (int callers : {1, 8, 32}) rc |= RunRow(dir, callers, seconds);
  return rc;
}
