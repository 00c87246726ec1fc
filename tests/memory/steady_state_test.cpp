#include <doctest/doctest.h>

#include <cstdlib>

#include "heap_counter.hpp"

TEST_CASE("the heap counter sees a malloc made by project code") {
  if (!loom::test::heap_hooks_active()) {
    MESSAGE("skipped: sanitizer build owns malloc");
    return;
  }
  loom::test::reset_heap_counts();
  void* volatile p = std::malloc(64);
  std::free(p);
  CHECK(loom::test::heap_counts().project_calls >= 1);
  loom::test::reset_heap_counts();
  loom::test::enter_foreign();
  p = std::malloc(64);
  std::free(p);
  loom::test::leave_foreign();
  CHECK(loom::test::heap_counts().foreign_calls >= 1);
  CHECK(loom::test::heap_counts().project_calls == 0);
}
