// Delivers the callbacks of finished jobs (README "Callbacks"): a few threads claim due
// deliveries from the JobStore, POST the job document (the body of GET /v1/jobs/{id}) signed
// with Jampacker-Signature, and record every attempt as a "callback" event of the job, with the
// next attempt's time (exponential backoff with jitter, callback_retry.h) or the end.
//
// Every attempt resolves the host again and connects only to the addresses it checked, so a
// name that now resolves to a private address (DNS rebinding) is refused then too. https is
// verified against the system's CA store (OpenSSL default paths) and the URL's host name; a
// certificate that does not verify is a failed attempt. Redirects are not followed (a 3xx is a
// failure). Pending deliveries live in the store: a restart resumes them, and an attempt cut
// short by Stop is not recorded, so it is made again once its claim runs out (at least once).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "service/callback/callback_retry.h"
#include "service/common/env.h"
#include "service/store/job_store.h"

namespace jp::service {

struct CallbackOptions {
  std::string secret;  // the HMAC key (callback_secret.h)
  CallbackRetryPolicy retry;
  std::chrono::milliseconds timeout{10'000};     // --callback-timeout-ms: one whole attempt
  bool allow_private = false;                    // --allow-private-callbacks
  int threads = 2;                               // deliveries in flight at once
  std::chrono::milliseconds poll_interval{200};  // idle threads look for due deliveries this often
};

// What one attempt came to: an HTTP status, or why there was none.
struct CallbackOutcome {
  int status = 0;         // 0: no response
  std::string error;      // set when status == 0
  bool canceled = false;  // cut short by Stop: not recorded
};

class CallbackDeliverer {
 public:
  CallbackDeliverer(JobStore& store, CallbackOptions options, Env& env = RealEnv());
  ~CallbackDeliverer();  // Stop() if still running
  CallbackDeliverer(const CallbackDeliverer&) = delete;
  CallbackDeliverer& operator=(const CallbackDeliverer&) = delete;

  void Start();
  // Cancels attempts in flight (unrecorded) and returns when every thread has exited.
  void Stop();

 private:
  class Attempts;  // the HTTP client's in-flight attempts (Beast/Asio stay in the .cpp)

  void Run(int index);
  void Deliver(const CallbackDelivery& delivery, const std::string& deliverer);

  JobStore& store_;
  CallbackOptions options_;
  Env& env_;
  const std::string name_prefix_;
  std::unique_ptr<Attempts> attempts_;
  std::mutex mu_;
  std::condition_variable wake_;
  bool started_ = false;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

// The payload of a "callback" event: {"attempt", "status" (null without a response), "error"
// (only then), "delivered", "next_retry_at" (RFC 3339, null when none follows)}.
std::string CallbackEventPayload(int attempt, const CallbackOutcome& outcome, bool delivered,
                                 std::optional<std::int64_t> next_attempt_ms);

}  // namespace jp::service
