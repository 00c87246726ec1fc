// Simulation port: the host's monotonic clock, for runs against wall time
// (live replay pacing, benchmarks). Tests and deterministic replays use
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

}  // namespace loom::hal::sim
