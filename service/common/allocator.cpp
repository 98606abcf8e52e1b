#include "service/common/allocator.h"

#include <malloc.h>

namespace jp::service {

namespace {
constexpr int kTrimThreshold = 256 << 20;  // freed heap kept before trimming (bytes)
constexpr int kTopPad = 64 << 20;          // extra heap asked for at each growth
constexpr int kMmapThreshold = 32 << 20;   // blocks below this come from the heap, not mmap
}  // namespace

bool KeepFreedMemoryForPlanning() {
  // mallopt returns 1 on success. Setting M_MMAP_THRESHOLD also stops glibc's dynamic threshold.
  const bool trim = mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  const bool pad = mallopt(M_TOP_PAD, kTopPad) == 1;
  const bool mmap = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  return trim && pad && mmap;
}

}  // namespace jp::service
