// See planning_obstacles.hpp.
#include "algo/planning/planning_obstacles.hpp"

#include <algorithm>
#include <cmath>

namespace loom {
namespace {

NedPoint position_of(const VehicleState& s) {
  return NedPoint{s.position.x_m, s.position.y_m, s.position.z_m};
}

float dot(const NedPoint& a, const NedPoint& b) { return a.x_m * b.x_m + a.y_m * b.y_m + a.z_m * b.z_m; }

// Body (x forward, y right, z down) to NED, ZYX Euler.
NedPoint body_to_ned(const VehicleState& s, float bx, float by, float bz) {
  const float cr = std::cos(s.attitude.roll_rad), sr = std::sin(s.attitude.roll_rad);
  const float cp = std::cos(s.attitude.pitch_rad), sp = std::sin(s.attitude.pitch_rad);
  const float cy = std::cos(s.attitude.yaw_rad), sy = std::sin(s.attitude.yaw_rad);
  return NedPoint{cy * cp * bx + (cy * sp * sr - sy * cr) * by + (cy * sp * cr + sy * sr) * bz,
                  sy * cp * bx + (sy * sp * sr + cy * cr) * by + (sy * sp * cr - cy * sr) * bz,
                  -sp * bx + cp * sr * by + cp * cr * bz};
}

bool usable(const VehicleState& s) {
  return s.valid && std::isfinite(s.position.x_m) && std::isfinite(s.position.y_m) &&
         std::isfinite(s.position.z_m) && std::isfinite(s.attitude.yaw_rad);
}

}  // namespace

NedPoint camera_ray_ned(const PinholeIntrinsics& camera, float u_px, float v_px, const VehicleState& state) {
  const float xc = static_cast<float>((u_px - camera.cx_px) / camera.fx_px);
  const float yc = static_cast<float>((v_px - camera.cy_px) / camera.fy_px);
  const NedPoint d = body_to_ned(state, 1.0f, xc, yc);
  const float n = std::sqrt(dot(d, d));
  return NedPoint{d.x_m / n, d.y_m / n, d.z_m / n};
}

bool frontal_static_obstacle(const ExpansionResult& r, const VehicleState& state, const PinholeIntrinsics& camera,
                             const PlanningObstacleConfig& config, PredictedObstacle* out) {
  if (!r.obstacle || !usable(state) || camera.fx_px <= 0.0) return false;
  const BoundingBox& b = r.obstacle_box;  // ROI pixels; the free zones are the ROI outside it
  const float u = static_cast<float>(r.roi.x) + 0.5f * (b.min_x + b.max_x);
  const float v = static_cast<float>(r.roi.y) + 0.5f * (b.min_y + b.max_y);
  const NedPoint ray = camera_ray_ned(camera, u, v, state);
  const NedVelocity vel{state.velocity.vx_mps, state.velocity.vy_mps, state.velocity.vz_mps};
  const float closing_mps = ray.x_m * vel.vx_mps + ray.y_m * vel.vy_mps + ray.z_m * vel.vz_mps;
  float range_m = config.default_frontal_range_m;
  if (r.ttc_s > 0.0 && std::isfinite(r.ttc_s) && closing_mps > config.min_closing_speed_mps)
    range_m = closing_mps * static_cast<float>(r.ttc_s);
  range_m = std::clamp(range_m, config.min_frontal_range_m, config.max_frontal_range_m);
  // Extent: the ROI minus the free zones (Eq. 8-9), i.e. the box, at the range.
  const float extent_px = std::max(r.roi.width - r.zones.left_px - r.zones.right_px,
                                   r.roi.height - r.zones.up_px - r.zones.down_px);
  const float radius_m =
      std::max(config.min_frontal_radius_m, 0.5f * extent_px * range_m / static_cast<float>(camera.fx_px));
  const NedPoint p = position_of(state);
  // The sphere's surface at the range: its centre one radius further on.
  const float centre_m = range_m + radius_m;
  *out = PredictedObstacle{};
  out->position = NedPoint{p.x_m + ray.x_m * centre_m, p.y_m + ray.y_m * centre_m, p.z_m + ray.z_m * centre_m};
  out->radius_m = radius_m;
  // Known along the ray to the TTC's precision, across it to the box centre's.
  out->line_of_sight_ned = ray;
  out->range_std_m = config.frontal_range_std_fraction * range_m;
  out->position_std_m = config.frontal_bearing_std_rad * range_m;
  const float fy_px = static_cast<float>(camera.fy_px > 0.0 ? camera.fy_px : camera.fx_px);
  const float up_m = r.zones.up_px * range_m / fy_px, down_m = r.zones.down_px * range_m / fy_px;
  if (up_m < config.frontal_min_passage_m || down_m < config.frontal_min_passage_m) {
    // A column: its line of sight horizontal (PredictedObstacle).
    out->column_half_height_m = config.frontal_column_half_height_m;
    const float h = std::sqrt(ray.x_m * ray.x_m + ray.y_m * ray.y_m);
    out->line_of_sight_ned = h > 1e-3f ? NedPoint{ray.x_m / h, ray.y_m / h, 0.0f} : NedPoint{};
  }
  return true;
}

bool is_moving_obstacle(const ObstacleStateReport& r, const PlanningObstacleConfig& config) {
  // The velocity's spread: the RMS of its axes, as the obstacle's below.
  const double vel_std = std::sqrt(std::max(0.0, r.velocity_covariance_ned_m2ps2.trace() / 3.0));
  if (config.measured_velocity_fraction > 0.0f &&
      !(vel_std <= config.measured_velocity_fraction * r.prior_speed_std_mps))
    return false;
  return !(config.moving_speed_sigmas > 0.0f) || r.velocity_ned_mps.norm() > config.moving_speed_sigmas * vel_std;
}

std::size_t states_to_obstacles(const ObstacleStateReports& states, const PlanningObstacleConfig& config,
                                PredictedObstacle* out, std::size_t capacity) {
  std::size_t n = 0;
  for (const ObstacleStateReport& r : states) {
    if (n >= capacity) break;
    if (r.bearing_updates == 0 || !r.position_ned_m.allFinite() || !r.velocity_ned_mps.allFinite()) continue;
    if (!is_moving_obstacle(r, config)) continue;
    PredictedObstacle& o = out[n];
    o.position = NedPoint{static_cast<float>(r.position_ned_m.x()), static_cast<float>(r.position_ned_m.y()),
                          static_cast<float>(r.position_ned_m.z())};
    o.velocity = NedVelocity{static_cast<float>(r.velocity_ned_mps.x()), static_cast<float>(r.velocity_ned_mps.y()),
                             static_cast<float>(r.velocity_ned_mps.z())};
    o.radius_m = std::max(config.min_track_radius_m, static_cast<float>(0.5 * r.size_m));
    const double vel_var = std::max(0.0, r.velocity_covariance_ned_m2ps2.trace() / 3.0);
    // The spread along the line of sight (the range's) and across it (the
    // RMS of the two bearing axes): a monocular state is a long, thin cloud.
    const double range = r.relative_position_ned_m.norm();
    if (range > 1e-3) {
      const Eigen::Vector3d u = r.relative_position_ned_m / range;
      const double along_var = std::max(0.0, u.dot(r.position_covariance_ned_m2 * u));
      const double across_var = std::max(0.0, (r.position_covariance_ned_m2.trace() - along_var) / 2.0);
      o.line_of_sight_ned = NedPoint{static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z())};
      o.range_std_m = static_cast<float>(std::sqrt(along_var));
      o.position_std_m = static_cast<float>(std::sqrt(across_var));
    } else {
      o.position_std_m = static_cast<float>(std::sqrt(std::max(0.0, r.position_covariance_ned_m2.trace() / 3.0)));
    }
    o.velocity_std_mps = static_cast<float>(std::sqrt(vel_var));
    o.accel_psd_m2_per_s3 = config.track_accel_psd_m2_per_s3;
    if (!std::isfinite(o.radius_m) || !std::isfinite(o.position_std_m) || !std::isfinite(o.range_std_m) ||
        !std::isfinite(o.velocity_std_mps))
      continue;
    ++n;
  }
  return n;
}

std::size_t tracks_to_obstacles(const ObstacleList& list, const VehicleState& state,
                                const PinholeIntrinsics& camera, const PlanningObstacleConfig& config,
                                PredictedObstacle* out, std::size_t capacity) {
  if (!usable(state) || camera.fx_px <= 0.0) return 0;
  const NedPoint p = position_of(state);
  const NedVelocity own{state.velocity.vx_mps, state.velocity.vy_mps, state.velocity.vz_mps};
  const float f_px = static_cast<float>(camera.fx_px);
  std::size_t n = 0;
  for (const ObstacleEntry& e : list) {
    if (e.source != ObstacleSource::kTrack || n >= capacity) continue;
    const float u = 0.5f * (e.box_px.min_x + e.box_px.max_x);
    const float v = 0.5f * (e.box_px.min_y + e.box_px.max_y);
    const NedPoint ray = camera_ray_ned(camera, u, v, state);
    const float size_px = std::sqrt(std::max(1.0f, e.box_px.width() * e.box_px.height()));
    const float closing_mps = ray.x_m * own.vx_mps + ray.y_m * own.vy_mps + ray.z_m * own.vz_mps;
    float range_m = config.track_size_prior_m * f_px / size_px;
    if (e.ttc_s > 0.0f && closing_mps > config.min_closing_speed_mps) range_m = closing_mps * e.ttc_s;
    range_m = std::clamp(range_m, config.min_track_range_m, config.max_track_range_m);
    // Relative velocity: the range rate along the ray (expansion: -range *
    // rate) and the bearing rate across it (image velocity / f * range).
    const float range_rate_mps = -range_m * e.expansion_rate_per_s;
    const NedPoint right = camera_ray_ned(camera, u + 1.0f, v, state);
    const NedPoint down = camera_ray_ned(camera, u, v + 1.0f, state);
    const float ax = e.vx_pxps * range_m, ay = e.vy_pxps * range_m;  // (m/s) per unit ray change per pixel
    PredictedObstacle o;
    o.position = NedPoint{p.x_m + ray.x_m * range_m, p.y_m + ray.y_m * range_m, p.z_m + ray.z_m * range_m};
    o.velocity = NedVelocity{own.vx_mps + ray.x_m * range_rate_mps + (right.x_m - ray.x_m) * ax + (down.x_m - ray.x_m) * ay,
                             own.vy_mps + ray.y_m * range_rate_mps + (right.y_m - ray.y_m) * ax + (down.y_m - ray.y_m) * ay,
                             own.vz_mps + ray.z_m * range_rate_mps + (right.z_m - ray.z_m) * ax + (down.z_m - ray.z_m) * ay};
    o.radius_m = 0.5f * config.track_size_prior_m;
    o.position_std_m = config.track_range_std_fraction * range_m;
    o.velocity_std_mps = config.track_velocity_std_mps;
    o.accel_psd_m2_per_s3 = config.track_accel_psd_m2_per_s3;
    out[n++] = o;
  }
  return n;
}

}  // namespace loom
