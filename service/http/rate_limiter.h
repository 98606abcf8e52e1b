// Per-API-key rate limits (serve --rate-limit-rps / --rate-limit-burst): one token bucket per
// key that refills at `rate` tokens a second up to `burst`; every authenticated request takes one.
// Time comes from the Env, so tests drive a FakeEnv instead of sleeping.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_map>

#include "service/common/env.h"

namespace jp::service {

// One bucket, full when first seen. Pure arithmetic over the times it is given.
class TokenBucket {
 public:
  TokenBucket(double rate_per_s, double burst, std::int64_t now_ms)
      : rate_per_ms_(rate_per_s / 1000), burst_(burst), tokens_(burst), last_ms_(now_ms) {}
  // Takes a token and returns 0, or takes nothing and returns the milliseconds until one is
  // there. A clock that steps back refills nothing (and never makes a debt).
  std::int64_t Take(std::int64_t now_ms);

 private:
  double rate_per_ms_;
  double burst_;
  double tokens_;
  std::int64_t last_ms_;
};

class RateLimiter {
 public:
  // rate_per_s > 0 and burst >= 1.
  RateLimiter(double rate_per_s, double burst, Env& env)
      : rate_per_s_(rate_per_s), burst_(burst), env_(env) {}
  // 0 when `key_id` may make a request now; else the seconds to wait, rounded up (>= 1): the
  // Retry-After of its 429. Buckets are only made for authenticated keys, so there are at most
  // as many as keys exist (kMaxActiveKeys active, plus revoked ones seen before revocation).
  std::int64_t RetryAfterSeconds(const std::string& key_id);

 private:
  const double rate_per_s_;
  const double burst_;
  Env& env_;
  std::mutex mu_;
  std::unordered_map<std::string, TokenBucket> buckets_;  // (mu_)
};

}  // namespace jp::service
