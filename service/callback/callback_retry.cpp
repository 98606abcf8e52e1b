#include "service/callback/callback_retry.h"

#include <algorithm>

namespace jp::service {

std::int64_t CallbackBackoffMs(const CallbackRetryPolicy& policy, int attempts) {
  std::int64_t base = std::max<std::int64_t>(policy.initial_ms, 1);
  // Doubling stops at the cap, so no shift can overflow however many attempts there were.
  for (int i = 1; i < attempts && base < policy.max_interval_ms; ++i) base *= 2;
  return std::min(base, std::max(policy.max_interval_ms, policy.initial_ms));
}

std::optional<std::int64_t> NextCallbackAttemptMs(const CallbackRetryPolicy& policy, int attempts,
                                                  std::int64_t finished_at_ms, std::int64_t now_ms,
                                                  double jitter) {
  const std::int64_t base = CallbackBackoffMs(policy, attempts);
  const double j = std::clamp(jitter, 0.0, 1.0);
  const std::int64_t delay = base - base / 2 + static_cast<std::int64_t>(j * (base / 2));
  const std::int64_t next = now_ms + delay;
  if (next > finished_at_ms + policy.window_ms) return std::nullopt;
  return next;
}

}  // namespace jp::service
