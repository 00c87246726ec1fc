// The project's one sampling generator for RANSAC (algo/expansion/similarity_fit.cpp,
// algo/motion/homography.cpp): the Park-Miller "minimal standard" multiplicative
// congruential generator (multiplier 48271, modulus 2^31 - 1). Small, pure
// and reproducible: the same seed gives the same samples on every target,
// which is what makes the fits deterministic.
#pragma once
#include <cstdint>

namespace loom {

struct ParkMiller {
  std::uint32_t state;

  // 0 and the modulus are fixed points of the recurrence (every draw would
  // be 0), so they are replaced by 1.
  static ParkMiller seeded(std::uint32_t seed) {
    const std::uint32_t s = seed % 2147483647u;
    return ParkMiller{s == 0 ? 1u : s};
  }
  std::uint32_t next() {
    state = static_cast<std::uint32_t>((std::uint64_t(state) * 48271u) % 2147483647u);
    return state;
  }
};

}  // namespace loom
