// See state_jump.hpp.
#include "firmware/state_jump.hpp"

#include <cmath>

namespace loom::fw {

bool state_jumped(const hal::VehicleState& before, const hal::VehicleState& after, double dt_s,
                  const StateJumpConfig& config) {
  if (!before.valid || !after.valid || !(dt_s > 0.0 && dt_s <= config.max_gap_s)) return false;
  double dv_sq = 0.0, dp_sq = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double v0 = before.velocity_ned_mps[i], v1 = after.velocity_ned_mps[i];
    const double dp = double(after.position_ned_m[i]) - double(before.position_ned_m[i]) - 0.5 * (v0 + v1) * dt_s;
    dv_sq += (v1 - v0) * (v1 - v0);
    dp_sq += dp * dp;
  }
  if (!std::isfinite(dv_sq) || !std::isfinite(dp_sq)) return false;
  const double dv_max = config.max_accel_mps2 * dt_s + config.velocity_noise_mps;
  const double dp_max = 0.5 * config.max_accel_mps2 * dt_s * dt_s + config.position_noise_m;
  return dv_sq > dv_max * dv_max || dp_sq > dp_max * dp_max;
}

}  // namespace loom::fw
