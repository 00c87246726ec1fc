// Counts heap calls in this test binary by replacing the global operator
// new/delete and glibc's malloc family. A "foreign" depth marks calls made
// from inside OpenCV (the detector reports its OpenCV calls through
// loom::ForeignCallObserver), so project allocations and OpenCV's own are
// counted apart.
#pragma once
#include <cstddef>
#include <cstdint>

namespace loom::test {

struct HeapCounts {
  std::uint64_t project_calls = 0;   // new/malloc outside any foreign call
  std::uint64_t foreign_calls = 0;   // new/malloc while inside OpenCV
};

HeapCounts heap_counts();
void reset_heap_counts();
void enter_foreign();
void leave_foreign();
// Bytes currently in use on the heap (glibc mallinfo2), all callers.
std::size_t heap_in_use_bytes();
// False where the hooks cannot work (sanitizer builds replace malloc themselves).
bool heap_hooks_active();

}  // namespace loom::test
