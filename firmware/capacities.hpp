// The firmware's fixed capacities: the task table, the memory map and the
// pools carved at start-up (docs/architecture.md, "Memory").
#pragma once
#include <cstddef>

#include "algo/common/capacities.hpp"

namespace loom::cap {

inline constexpr int kMaxTasks = 16;
inline constexpr int kMaxMemoryRegions = 32;          // named regions carved at start-up (memory map rows)
inline constexpr int kFramePoolSlots = 3;             // capture, processing, spare
inline constexpr int kMatPoolBlocks = 8;              // OpenCV matrices from the sealed pool
// One block holds the largest descriptor matrix the detector makes.
inline constexpr std::size_t kMatPoolBlockBytes = std::size_t(kMaxKeypointsPerFrame) * kMaxDescriptorBytes;

}  // namespace loom::cap
