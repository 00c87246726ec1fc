// Simulation port: the host's monotonic clock, for runs against wall time
// (live replay pacing, benchmarks), and the thread's CPU time as a task
// timer for long accelerated runs (the soak). Tests and deterministic replays use
// hal::SteppedClock instead.
#pragma once
#include <cstdint>

#include "hal/clock.hpp"

namespace loom::hal::sim {

class HostMonotonicClock final : public hal::Clock {
 public:
  HostMonotonicClock() = default;
  // CLOCK_MONOTONIC in microseconds: never steps back, unaffected by wall-clock
  // changes; its zero is arbitrary (usually boot), so only differences mean anything.
  std::int64_t now_us() const override;
};

// The calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID) in microseconds:
// a task timer that does not count the time other processes held the core.
// On a shared host (CI, a workstation building beside the run) wall time
// charges their preemption to the task; this does not, so an overrun
// counted against it is the task's own work. Not for pacing.
class ThreadCpuClock final : public hal::Clock {
 public:
  ThreadCpuClock() = default;
  std::int64_t now_us() const override;
};

}  // namespace loom::hal::sim
