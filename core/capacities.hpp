// Capacities every layer shares: the largest frame the module accepts.
//
// Each layer keeps its own capacities in one file beside its code, all in
// namespace loom::cap with the unit in the name:
//   core/capacities.hpp        frames (this file)
//   algo/common/capacities.hpp the algorithms' containers, by method
//   firmware/capacities.hpp    tasks, memory regions, pools
//   hal/sim/capacities.hpp     the simulation port's recordings and logs
// Changing a capacity changes the memory map printed at start-up
// (firmware/memory_pools.hpp) and nothing else.
#pragma once
#include <cstddef>

namespace loom::cap {

inline constexpr int kMaxImageWidth_px = 1280;
inline constexpr int kMaxImageHeight_px = 960;
inline constexpr std::size_t kMaxImageBytes = std::size_t(kMaxImageWidth_px) * kMaxImageHeight_px;

}  // namespace loom::cap
