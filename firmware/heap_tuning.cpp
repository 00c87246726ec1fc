// See heap_tuning.hpp.
#include "firmware/heap_tuning.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace loom::fw {

bool keep_freed_heap_memory() {
#if defined(__GLIBC__)
  constexpr int kMmapThreshold_bytes = 64 << 20;   // above any scratch OpenCV takes per frame
  constexpr int kTrimThreshold_bytes = 256 << 20;  // never give the top of the heap back mid-flight
  return ::mallopt(M_MMAP_THRESHOLD, kMmapThreshold_bytes) == 1 && ::mallopt(M_TRIM_THRESHOLD, kTrimThreshold_bytes) == 1;
#else
  return false;
#endif
}

}  // namespace loom::fw
