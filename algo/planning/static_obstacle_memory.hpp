// The still obstacles the planner keeps after the size-expansion detector
// saw them (seed 000, Algorithm 1's Obs, turned into a sphere ahead by
// algo/planning/planning_obstacles). The detector flags an obstacle only while
// it expands in the image: once the vehicle brakes, turns or climbs, the
// flag stops although the obstacle is still there, and a planner that
// forgot it would plan straight back through it (seed 001 III.3 plans
// against every known obstacle; a static one does not go away when it is
// out of sight). So each detection is remembered in the world frame:
//
//   observe(o, t): a sphere that overlaps a remembered one (centre distance
//     below the sum of the radii; horizontal distance when either is a
//     column) replaces it (the newer is from closer, so its range is the
//     better one, and its radius is at least the old one's; a column stays
//     a column); otherwise it is added, replacing the oldest when full
//     (counted).
//   fill(t): every sphere seen within forget_after_s.
//
// forget_after_s is a time in which the vehicle flies well past what it
// saw: 10 s at the 2 m/s cruise of seed 000 section 5.4 is 20 m, against
// detections 1-3 m ahead. No heap, no clocks (times are the caller's).
#pragma once
#include <cstddef>
#include <cstdint>

#include "algo/common/capacities.hpp"
#include "algo/planning/predicted_obstacle.hpp"

namespace loom {

struct StaticObstacleMemoryConfig {
  float forget_after_s = 10.0f;
};

class StaticObstacleMemory {
 public:
  explicit StaticObstacleMemory(const StaticObstacleMemoryConfig& config = StaticObstacleMemoryConfig{})
      : config_(config) {}

  void observe(const PredictedObstacle& obstacle, double t_s);
  // Writes the remembered spheres (still: zero velocity) into `out`; returns how many.
  std::size_t fill(double t_s, PredictedObstacle* out, std::size_t capacity) const;
  void clear() { count_ = 0; }

  std::size_t size() const { return count_; }
  std::uint32_t replaced_when_full() const { return replaced_when_full_; }

 private:
  struct Entry {
    PredictedObstacle obstacle;
    double seen_s = 0.0;
  };
  StaticObstacleMemoryConfig config_;
  Entry entries_[cap::kMaxRememberedStillObstacles];
  std::size_t count_ = 0;
  std::uint32_t replaced_when_full_ = 0;
};

}  // namespace loom
