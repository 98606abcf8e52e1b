// When a failed callback is tried again: exponential backoff with jitter inside a bounded window
// that counts from the job's finish (README "Callbacks"; the flags are serve's).
#pragma once

#include <cstdint>
#include <optional>

namespace jp::service {

struct CallbackRetryPolicy {
  std::int64_t initial_ms = 1000;          // --callback-retry-initial-ms: the first retry's base
  std::int64_t max_interval_ms = 300'000;  // the base stops doubling here (5 min)
  std::int64_t window_ms = 3'600'000;  // --callback-retry-window-ms: no attempt after finish + this
};

// The base delay after the `attempts`-th failed attempt (1, 2, ...): initial_ms * 2^(attempts-1),
// at most max_interval_ms.
std::int64_t CallbackBackoffMs(const CallbackRetryPolicy& policy, int attempts);

// When to try again after the `attempts`-th failure at now_ms: a uniformly jittered time in the
// upper half of the base delay ("equal jitter": base/2 + jitter * base/2, jitter in [0, 1)), so
// receivers coming back up are not hit by every delivery at once; nullopt when that time is past
// the window (give up).
std::optional<std::int64_t> NextCallbackAttemptMs(const CallbackRetryPolicy& policy, int attempts,
                                                  std::int64_t finished_at_ms, std::int64_t now_ms,
                                                  double jitter);

}  // namespace jp::service
