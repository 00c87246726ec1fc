// hal/sim/host_clock: the host clock is monotonic and counts microseconds.
#include <doctest/doctest.h>

#include <time.h>

#include <cstdint>

#include "hal/sim/host_clock.hpp"

TEST_CASE("host monotonic clock: never goes back and advances with real time in microseconds") {
  const loom::hal::sim::HostMonotonicClock clock;
  std::int64_t previous = clock.now_us();
  CHECK(previous > 0);
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t now = clock.now_us();
    REQUIRE(now >= previous);
    previous = now;
  }
  const std::int64_t before = clock.now_us();
  const timespec pause{0, 20 * 1000 * 1000};  // 20 ms
  ::nanosleep(&pause, nullptr);
  const std::int64_t elapsed_us = clock.now_us() - before;
  CHECK(elapsed_us >= 20000);
  CHECK(elapsed_us < 20000 * 1000);  // microseconds, not nanoseconds
}
