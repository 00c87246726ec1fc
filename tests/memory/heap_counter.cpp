// See heap_counter.hpp. Sanitizer runtimes own malloc; there the hooks are
// compiled out and heap_hooks_active() says so, and the test skips.
#include "heap_counter.hpp"

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::uint64_t> g_project_calls{0};
std::atomic<std::uint64_t> g_foreign_calls{0};
thread_local int t_foreign_depth = 0;

[[maybe_unused]] void count_one() {
  if (t_foreign_depth > 0)
    g_foreign_calls.fetch_add(1, std::memory_order_relaxed);
  else
    g_project_calls.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if !defined(LOOM_SANITIZED)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  count_one();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  count_one();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count_one();
  return __libc_realloc(p, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  count_one();
  void* p = __libc_memalign(align, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* aligned_alloc(std::size_t align, std::size_t n) {
  count_one();
  return __libc_memalign(align, n);
}
void* memalign(std::size_t align, std::size_t n) {
  count_one();
  return __libc_memalign(align, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace loom::test {

HeapCounts heap_counts() {
  return HeapCounts{g_project_calls.load(), g_foreign_calls.load()};
}
void reset_heap_counts() {
  g_project_calls = 0;
  g_foreign_calls = 0;
}
void enter_foreign() { ++t_foreign_depth; }
void leave_foreign() { --t_foreign_depth; }
std::size_t heap_in_use_bytes() { return mallinfo2().uordblks; }
bool heap_hooks_active() {
#if defined(LOOM_SANITIZED)
  return false;
#else
  return true;
#endif
}

}  // namespace loom::test
