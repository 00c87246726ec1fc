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

TEST_CASE("thread CPU clock: advances with the thread's work, not with a sleep") {
  const loom::hal::sim::ThreadCpuClock clock;
  const std::int64_t start = clock.now_us();
  const timespec pause{0, 50 * 1000 * 1000};  // 50 ms asleep: no CPU time
  ::nanosleep(&pause, nullptr);
  const std::int64_t after_sleep = clock.now_us();
  CHECK(after_sleep - start < 20000);
  // Work until the CPU clock has moved 5 ms; the wall clock bounds the wait.
  const loom::hal::sim::HostMonotonicClock wall;
  const std::int64_t wall_start = wall.now_us();
  volatile std::uint64_t sum = 0;
  while (clock.now_us() - after_sleep < 5000 && wall.now_us() - wall_start < 5000000) {
    for (int i = 0; i < 10000; ++i) sum = sum + static_cast<std::uint64_t>(i);
  }
  CHECK(clock.now_us() - after_sleep >= 5000);
}
