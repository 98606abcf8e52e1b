#include "service/http/rate_limiter.h"

#include <algorithm>
#include <cmath>

namespace jp::service {

std::int64_t TokenBucket::Take(std::int64_t now_ms) {
  if (now_ms > last_ms_) {
    tokens_ = std::min(burst_, tokens_ + static_cast<double>(now_ms - last_ms_) * rate_per_ms_);
  }
  last_ms_ = now_ms;  // also after a step back: refill resumes from the new reading
  if (tokens_ >= 1) {
    tokens_ -= 1;
    return 0;
  }
  return std::max<std::int64_t>(1,
                                static_cast<std::int64_t>(std::ceil((1 - tokens_) / rate_per_ms_)));
}

std::int64_t RateLimiter::RetryAfterSeconds(const std::string& key_id) {
  const std::int64_t now_ms = env_.NowMs();
  std::lock_guard<std::mutex> lock(mu_);
  auto it = buckets_.try_emplace(key_id, rate_per_s_, burst_, now_ms).first;
  const std::int64_t wait_ms = it->second.Take(now_ms);
  return wait_ms == 0 ? 0 : (wait_ms + 999) / 1000;
}

}  // namespace jp::service
