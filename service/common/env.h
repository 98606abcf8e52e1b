// What the service takes from its surroundings: wall-clock time, secure randomness and waiting.
// Passed to stores, workers and the server, so tests substitute a fake clock (FakeEnv) for
// sleeps and every id comes from one audited random source.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace jp::service {

class Env {
 public:
  virtual ~Env() = default;
  // Unix epoch milliseconds, as jobs and leases record time.
  virtual std::int64_t NowMs() = 0;
  // `n` bytes from a cryptographically secure source (getrandom(2) for the real Env).
  virtual void RandomBytes(void* out, std::size_t n) = 0;
  // Blocks the calling thread for `d` of this Env's time (FakeEnv: advances its clock instead).
  virtual void SleepFor(std::chrono::milliseconds d) = 0;
};

// The process's real Env: system clock, getrandom(2), std::this_thread::sleep_for.
Env& RealEnv();

// `bytes` random bytes from env, lower-case hex (2 * bytes characters).
std::string RandomHex(Env& env, std::size_t bytes);

// A settable clock for tests; randomness stays real (ids must still be unique).
class FakeEnv final : public Env {
 public:
  explicit FakeEnv(std::int64_t start_ms = 1'700'000'000'000) : now_ms_(start_ms) {}
  std::int64_t NowMs() override { return now_ms_.load(); }
  void RandomBytes(void* out, std::size_t n) override { RealEnv().RandomBytes(out, n); }
  void SleepFor(std::chrono::milliseconds d) override { Advance(d); }
  void Advance(std::chrono::milliseconds d) { now_ms_ += d.count(); }

 private:
  std::atomic<std::int64_t> now_ms_;
};

}  // namespace jp::service
