#include "service/common/env.h"

#include "service/common/hex.h"

#include <sys/random.h>

#include <cerrno>
#include <cstdlib>
#include <thread>
#include <vector>

namespace jp::service {
namespace {

class SystemEnv final : public Env {
 public:
  std::int64_t NowMs() override {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }

  void RandomBytes(void* out, std::size_t n) override {
    auto* p = static_cast<unsigned char*>(out);
    while (n > 0) {
      // Blocks only until the kernel's pool is first initialised (early boot); never fails
      // short for <= 256 bytes otherwise. EINTR is retried.
      ssize_t got = ::getrandom(p, n, 0);
      if (got < 0) {
        if (errno == EINTR) continue;
        std::abort();  // no secure randomness: handing out guessable ids would be worse
      }
      p += got;
      n -= static_cast<std::size_t>(got);
    }
  }

  void SleepFor(std::chrono::milliseconds d) override { std::this_thread::sleep_for(d); }
};

}  // namespace

Env& RealEnv() {
  static SystemEnv env;
  return env;
}

std::string RandomHex(Env& env, std::size_t bytes) {
  std::string raw(bytes, '\0');
  env.RandomBytes(raw.data(), raw.size());
  return HexEncode(raw);
}

}  // namespace jp::service
