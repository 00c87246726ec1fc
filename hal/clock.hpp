// HAL: monotonic time in microseconds. The simulation port's clock can be
// stopped and stepped, so replays and closed-loop runs are deterministic.
#pragma once
#include <cstdint>

namespace loom::hal {

class Clock {
 public:
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  virtual ~Clock() = default;
  virtual std::int64_t now_us() const = 0;
};

// A clock that moves only when told to (tests, replay, closed loop).
class SteppedClock final : public Clock {
 public:
  explicit SteppedClock(std::int64_t start_us = 0) : now_us_(start_us) {}
  std::int64_t now_us() const override { return now_us_; }
  void advance_us(std::int64_t delta_us) { now_us_ += delta_us; }
  void set_us(std::int64_t t_us) { now_us_ = t_us; }

 private:
  std::int64_t now_us_;
};

}  // namespace loom::hal
