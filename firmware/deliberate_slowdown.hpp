// A test knob for `loom_sim budget-check` (docs/timing-budget.md,
// "Instruction budgets"): with the CMake option
// LOOM_DELIBERATE_SLOWDOWN_PERCENT=N (0, the default: off), the detect task
// does more work (about 1.4 N % of its count), a useless hash over its frame's first row, so
// that a build can be shown to fail the 5 % gate. Never set in a flight build.
#pragma once
#include "core/image_view.hpp"

namespace loom::fw {

// The build's setting (0: off).
int deliberate_slowdown_percent();

// Off: returns at once. On: N x kSlowdownStepsPerPercent hash steps over
// the frame's first row (firmware/deliberate_slowdown.cpp).
void deliberate_slowdown(const GreyImageView& frame);

}  // namespace loom::fw
