// See heap_tuning.hpp.
#include "firmware/heap_tuning.hpp"

// __GLIBC__ is defined by the C library's own headers (features.h), not by
// the compiler: without a standard header before the test below, the
// function compiled to "return false" and the thresholds were never set
// (every frame then mapped, faulted in and trimmed OpenCV's scratch).
#include <cstddef>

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
