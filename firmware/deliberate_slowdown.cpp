// See deliberate_slowdown.hpp.
#include "firmware/deliberate_slowdown.hpp"

#include <cstdint>

#ifndef LOOM_DELIBERATE_SLOWDOWN_PERCENT
#define LOOM_DELIBERATE_SLOWDOWN_PERCENT 0
#endif

namespace loom::fw {

namespace {

// Serial hash steps per unit of the option. One step is about 9
// instructions (x86-64, -O2, measured by budget-check: N = 10 added 9.0 M
// instructions to every detect run), and detect's mean is about 63 M
// instructions on the Pi 4's table (OpenCV counted at SSE2), so N adds
// about 1.4 N % to detect's mean (+14.3 % at N = 10, docs/timing-budget.md,
// "A deliberately slowed build fails the gate").
constexpr long kSlowdownStepsPerPercent = 100000;

}  // namespace

int deliberate_slowdown_percent() { return LOOM_DELIBERATE_SLOWDOWN_PERCENT; }

void deliberate_slowdown(const GreyImageView& frame) {
  const long steps = kSlowdownStepsPerPercent * LOOM_DELIBERATE_SLOWDOWN_PERCENT;
  if (steps <= 0 || frame.data == nullptr || frame.width_px <= 0) return;
  std::uint32_t hash = 2166136261u;
  int x = 0;
  for (long k = 0; k < steps; ++k) {
    hash = (hash ^ frame.data[x]) * 16777619u;
    if (++x == frame.width_px) x = 0;
  }
  // A volatile store keeps the steps from being optimised away.
  volatile std::uint32_t sink = hash;
  (void)sink;
}

}  // namespace loom::fw
