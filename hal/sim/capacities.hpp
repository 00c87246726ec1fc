// The simulation port's fixed capacities (hal/sim/): recordings it replays
// and the commands it records.
#pragma once
#include "core/capacities.hpp"

namespace loom::cap {

// A recording longer than this is refused at open rather than truncated:
// 20000 frames is 11 minutes at 30 Hz, far beyond the development
// sequences (at most 400 frames).
inline constexpr int kMaxRecordingFrames = 20000;
// Longest file path the port builds without the heap (folder +
// "/frame_N.pgm"); a longer recording folder is refused at open.
inline constexpr int kMaxPathChars = 1024;
inline constexpr int kMaxLogLineChars = 256;
inline constexpr int kMaxCommandLogEntries = 4096;    // recording autopilot

}  // namespace loom::cap
