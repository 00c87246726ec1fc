// See static_obstacle_memory.hpp.
#include "algo/planning/static_obstacle_memory.hpp"

#include <algorithm>

namespace loom {

void StaticObstacleMemory::observe(const PredictedObstacle& obstacle, double t_s) {
  PredictedObstacle still = obstacle;
  still.velocity = NedVelocity{};
  for (std::size_t i = 0; i < count_; ++i) {
    Entry& e = entries_[i];
    // A column overlaps what stands within its radii horizontally.
    const bool column = e.obstacle.column_half_height_m > 0.0f || still.column_half_height_m > 0.0f;
    const float dx = e.obstacle.position.x_m - still.position.x_m, dy = e.obstacle.position.y_m - still.position.y_m;
    const float apart_m = column ? std::sqrt(dx * dx + dy * dy) : distance_m(e.obstacle.position, still.position);
    if (apart_m < e.obstacle.radius_m + still.radius_m) {
      still.radius_m = std::max(still.radius_m, e.obstacle.radius_m);
      if (e.obstacle.column_half_height_m > still.column_half_height_m) {
        // Once seen as a column, it stays one (the newer, nearer view may see less of it).
        still.column_half_height_m = e.obstacle.column_half_height_m;
        const NedPoint& u = still.line_of_sight_ned;
        const float h = std::sqrt(u.x_m * u.x_m + u.y_m * u.y_m);
        still.line_of_sight_ned = h > 1e-3f ? NedPoint{u.x_m / h, u.y_m / h, 0.0f} : NedPoint{};
      }
      e.obstacle = still;
      e.seen_s = t_s;
      return;
    }
  }
  if (count_ < cap::kMaxRememberedStillObstacles) {
    entries_[count_++] = Entry{still, t_s};
    return;
  }
  std::size_t oldest = 0;
  for (std::size_t i = 1; i < count_; ++i)
    if (entries_[i].seen_s < entries_[oldest].seen_s) oldest = i;
  entries_[oldest] = Entry{still, t_s};
  ++replaced_when_full_;
}

std::size_t StaticObstacleMemory::fill(double t_s, PredictedObstacle* out, std::size_t capacity) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < count_ && n < capacity; ++i)
    if (t_s - entries_[i].seen_s <= config_.forget_after_s) out[n++] = entries_[i].obstacle;
  return n;
}

}  // namespace loom
