// Helpers shared by the job store tests: a unique scratch database path and NewJob builders.
#pragma once

#include <atomic>
#include <cstdio>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "service/store/job_store.h"

namespace jp::service::testing_util {

// A fresh path under the gtest temp dir; the destructor removes the database and its WAL files.
class ScratchDb {
 public:
  ScratchDb() {
    static std::atomic<int> counter{0};
    path_ = ::testing::TempDir() + "jp_store_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter++) + ".db";
    Remove();
  }
  ~ScratchDb() { Remove(); }
  const std::string& path() const { return path_; }

 private:
  void Remove() {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::remove((path_ + suffix).c_str());
  }
  std::string path_;
};

inline NewJob MakeNewJob(std::int64_t now_ms, const std::string& body = "{\"order_id\":\"PO-1\"}",
                         const std::string& key = "") {
  NewJob j;
  j.order_json = body;
  j.idempotency_key = key;
  j.body_sha256 = "sha-of-" + body;  // the store compares digests, it never computes them
  j.total = 12;
  j.now_ms = now_ms;
  return j;
}

}  // namespace jp::service::testing_util
