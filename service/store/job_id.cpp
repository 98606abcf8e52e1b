#include "service/store/job_id.h"

#include <cstdint>
#include <mutex>
#include <random>

#include <unistd.h>

#include "service/common/hex.h"

namespace jp::service {

std::string NewJobId() {
  // One generator per process, seeded from the OS; a forked child reseeds on first use through
  // its own pid mixed in, so parent and child never hand out the same sequence.
  static std::mutex mu;
  static std::mt19937_64 rng;
  static long seeded_pid = -1;
  std::lock_guard<std::mutex> lock(mu);
  long pid = static_cast<long>(::getpid());
  if (seeded_pid != pid) {
    std::random_device rd;
    std::seed_seq seq{rd(), rd(), rd(), rd(), static_cast<unsigned>(pid)};
    rng.seed(seq);
    seeded_pid = pid;
  }
  std::uint64_t hi = rng(), lo = rng();
  std::string id = "j";
  AppendHex(hi, 8, &id);
  AppendHex(lo, 16, &id);
  return id;
}

}  // namespace jp::service
