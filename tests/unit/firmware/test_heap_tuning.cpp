// firmware/heap_tuning: the glibc thresholds are really set. The function
// once compiled to "return false" because __GLIBC__ was tested before any
// C library header had defined it.
#include <doctest/doctest.h>

#include <cstddef>

#include "firmware/heap_tuning.hpp"

TEST_CASE("keep_freed_heap_memory sets the thresholds on glibc") {
#if defined(LOOM_SANITIZED)
  // AddressSanitizer replaces the allocator, and its mallopt sets nothing.
  MESSAGE("skipped: the sanitizer's allocator is not glibc's");
#elif defined(__GLIBC__)
  CHECK(loom::fw::keep_freed_heap_memory());
#else
  CHECK_FALSE(loom::fw::keep_freed_heap_memory());
#endif
}
