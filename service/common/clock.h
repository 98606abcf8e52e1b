// Wall-clock time as the job store records it (Unix epoch milliseconds).
#pragma once

#include <chrono>
#include <cstdint>

namespace jp::service {

inline std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace jp::service
