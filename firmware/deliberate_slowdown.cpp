// See deliberate_slowdown.hpp.
#include "firmware/deliberate_slowdown.hpp"

#include <cstdint>

#ifndef LOOM_DELIBERATE_SLOWDOWN_PERCENT
#define LOOM_DELIBERATE_SLOWDOWN_PERCENT 0
#endif

namespace loom::fw {

namespace {

// Serial hash steps per percent. detect's mean is about 48 M instructions a
// run at both 320x240 and 640x480 (it describes the ROI reduced to at most
// 320 px wide), and one step is about 5 instructions (x86-64, -O2), so
// 100,000 steps add about 1 % to it at either size (the change budget-check
// measured is in docs/timing-budget.md, "Instruction budgets").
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
