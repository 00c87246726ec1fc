// Seed 001, section III.3, the constraints (predicted_obstacle.hpp).
#include "algo/planning/predicted_obstacle.hpp"

#include <algorithm>
#include <cmath>

namespace loom {

const char* to_string(Violation v) {
  switch (v) {
    case Violation::kNone: return "none";
    case Violation::kObstacle: return "obstacle";
    case Violation::kAltitude: return "altitude";
    case Violation::kGeofence: return "geofence";
  }
  return "?";
}

NedPoint predicted_position(const PredictedObstacle& o, float t_s) {
  return NedPoint{o.position.x_m + o.velocity.vx_mps * t_s, o.position.y_m + o.velocity.vy_mps * t_s,
                  o.position.z_m + o.velocity.vz_mps * t_s};
}

namespace {

// A standard deviation now grown as the constant-velocity prediction grows
// it (the header's sigma(t)): the velocity's spread and the acceleration's.
float grown_std_m(float std_now_m, const PredictedObstacle& o, float t_s) {
  const float t = std::max(t_s, 0.0f);
  const float sv = o.velocity_std_mps * t;
  return std::sqrt(std_now_m * std_now_m + sv * sv + o.accel_psd_m2_per_s3 * t * t * t / 3.0f);
}

// r with its component along the unit u multiplied by `scale`.
NedPoint scaled_along(const NedPoint& r, const NedPoint& u, float scale) {
  const float a = (r.x_m * u.x_m + r.y_m * u.y_m + r.z_m * u.z_m) * (scale - 1.0f);
  return NedPoint{r.x_m + a * u.x_m, r.y_m + a * u.y_m, r.z_m + a * u.z_m};
}

}  // namespace

float predicted_position_std_m(const PredictedObstacle& o, float t_s) { return grown_std_m(o.position_std_m, o, t_s); }

bool has_range_axis(const PredictedObstacle& o) {
  const NedPoint& u = o.line_of_sight_ned;
  return o.range_std_m > 0.0f && u.x_m * u.x_m + u.y_m * u.y_m + u.z_m * u.z_m > 0.25f;
}

float predicted_range_std_m(const PredictedObstacle& o, float t_s) { return grown_std_m(o.range_std_m, o, t_s); }

NedPoint zone_space(const NedPoint& r, const PredictedObstacle& o, float t_s, float base_m, float sigma_multiplier,
                    float* radius_m) {
  float R = base_m + sigma_multiplier * predicted_position_std_m(o, t_s);
  NedPoint q = r;
  if (has_range_axis(o)) {
    const float R_along = base_m + sigma_multiplier * predicted_range_std_m(o, t_s);
    q = scaled_along(q, o.line_of_sight_ned, R / R_along);
  }
  if (o.column_half_height_m > 0.0f) {
    const float R_h = kColumnWidening * R;
    q.z_m *= R_h / (kColumnStretch * o.column_half_height_m + R_h);
    R = R_h;
  }
  *radius_m = R;
  return q;
}

Approach closest_approach(const NedPoint& r0, const NedPoint& r1) {
  const double dx = double(r1.x_m) - r0.x_m, dy = double(r1.y_m) - r0.y_m, dz = double(r1.z_m) - r0.z_m;
  const double dd = dx * dx + dy * dy + dz * dz;
  double s = 0.0;
  if (dd > 0.0) s = std::min(std::max(-(double(r0.x_m) * dx + double(r0.y_m) * dy + double(r0.z_m) * dz) / dd, 0.0), 1.0);
  const double x = r0.x_m + s * dx, y = r0.y_m + s * dy, z = r0.z_m + s * dz;
  return Approach{static_cast<float>(s), static_cast<float>(std::sqrt(x * x + y * y + z * z))};
}

float first_entry(const NedPoint& r0, const NedPoint& r1, float radius_m) {
  const double R2 = double(radius_m) * radius_m;
  const double c = double(r0.x_m) * r0.x_m + double(r0.y_m) * r0.y_m + double(r0.z_m) * r0.z_m - R2;
  if (c < 0.0) return 0.0f;
  const double dx = double(r1.x_m) - r0.x_m, dy = double(r1.y_m) - r0.y_m, dz = double(r1.z_m) - r0.z_m;
  const double a = dx * dx + dy * dy + dz * dz;
  if (a <= 0.0) return -1.0f;
  const double b = 2.0 * (double(r0.x_m) * dx + double(r0.y_m) * dy + double(r0.z_m) * dz);
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return -1.0f;
  const double s = (-b - std::sqrt(disc)) / (2.0 * a);  // the entry root; c >= 0 puts it at s >= 0 when b < 0
  if (s < 0.0 || s >= 1.0) return -1.0f;
  // |r(s)| == R at s exactly: a touch without entering is not an entry.
  return disc == 0.0 ? -1.0f : static_cast<float>(s);
}

bool inside_airspace(const NedPoint& p, const Airspace& a, float inset_m) {
  const float altitude_m = -p.z_m;
  return altitude_m >= a.min_altitude_m + inset_m && altitude_m <= a.max_altitude_m - inset_m &&
         p.x_m >= a.north_min_m + inset_m && p.x_m <= a.north_max_m - inset_m && p.y_m >= a.east_min_m + inset_m &&
         p.y_m <= a.east_max_m - inset_m;
}

namespace {

Violation airspace_violation(const NedPoint& p, const Airspace& a, float inset_m) {
  const float altitude_m = -p.z_m;
  if (altitude_m < a.min_altitude_m + inset_m || altitude_m > a.max_altitude_m - inset_m) return Violation::kAltitude;
  if (!inside_airspace(p, a, inset_m)) return Violation::kGeofence;
  return Violation::kNone;
}

}  // namespace

ConstraintCheck check_trajectory(Span<const TrajectorySample> samples, Span<const PredictedObstacle> obstacles,
                                 const SafetyConfig& safety, const Airspace& airspace) {
  ConstraintCheck result;
  if (samples.empty()) return result;
  const std::size_t n = samples.size();
  for (std::size_t i = 0; i + 1 < n || (n == 1 && i == 0); ++i) {
    const TrajectorySample& a = samples[i];
    const TrajectorySample& b = n == 1 ? samples[i] : samples[i + 1];
    const float dt_s = b.t_s - a.t_s;
    const float dvx = b.velocity.vx_mps - a.velocity.vx_mps, dvy = b.velocity.vy_mps - a.velocity.vy_mps,
                dvz = b.velocity.vz_mps - a.velocity.vz_mps;
    // The parabola's largest distance from its chord over the step.
    const float bow_m = std::sqrt(dvx * dvx + dvy * dvy + dvz * dvz) * std::max(dt_s, 0.0f) / 8.0f;
    const float inset_m = safety.vehicle_radius_m + bow_m;
    float best_t = 0.0f;
    Violation best = Violation::kNone;
    int best_obstacle = -1;
    const Violation va = airspace_violation(a.position, airspace, inset_m);
    if (va != Violation::kNone) {
      best = va;
      best_t = a.t_s;
    } else {
      const Violation vb = airspace_violation(b.position, airspace, inset_m);
      if (vb != Violation::kNone) {
        best = vb;
        best_t = b.t_s;
      }
    }
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      const PredictedObstacle& o = obstacles[j];
      const NedPoint ca = predicted_position(o, a.t_s), cb = predicted_position(o, b.t_s);
      const float base_m = safety.vehicle_radius_m + safety.margin_m + o.radius_m + bow_m;
      // R is taken at the later sample (the spread grows), and so is the map.
      float R = 0.0f;
      const NedPoint r1 = zone_space(
          NedPoint{b.position.x_m - cb.x_m, b.position.y_m - cb.y_m, b.position.z_m - cb.z_m}, o, b.t_s, base_m,
          safety.sigma_multiplier, &R);
      float same_R = 0.0f;  // the map at b.t_s again: the same radius
      const NedPoint r0 = zone_space(
          NedPoint{a.position.x_m - ca.x_m, a.position.y_m - ca.y_m, a.position.z_m - ca.z_m}, o, b.t_s, base_m,
          safety.sigma_multiplier, &same_R);
      const float s = first_entry(r0, r1, R);
      if (s < 0.0f) continue;
      const float t = a.t_s + s * dt_s;
      if (best == Violation::kNone || t < best_t) {
        best = Violation::kObstacle;
        best_t = t;
        best_obstacle = static_cast<int>(j);
      }
    }
    if (best != Violation::kNone) {
      result.violation = best;
      result.time_s = best_t;
      result.obstacle_index = best_obstacle;
      result.segment_index = static_cast<int>(i);
      return result;
    }
    if (n == 1) break;
  }
  return result;
}

int select_nearest_obstacles(Span<const PredictedObstacle> in, const NedPoint& p, ObstacleSet& out) {
  out.clear();
  // Keep the kept ones sorted by clearance (insertion), so the worst is last.
  float clearance[cap::kMaxPlanningObstacles] = {};
  int dropped = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const float c = distance_m(in[i].position, p) - in[i].radius_m;
    std::size_t k = out.size();
    if (out.full()) {
      if (!(c < clearance[k - 1])) {
        ++dropped;
        continue;
      }
      ++dropped;  // the current last is pushed out
      --k;
    } else {
      out.resize(k + 1);
    }
    while (k > 0 && c < clearance[k - 1]) {
      out[k] = out[k - 1];
      clearance[k] = clearance[k - 1];
      --k;
    }
    out[k] = in[i];
    clearance[k] = c;
  }
  return dropped;
}

bool is_still(const PredictedObstacle& o) {
  return o.velocity.vx_mps == 0.0f && o.velocity.vy_mps == 0.0f && o.velocity.vz_mps == 0.0f &&
         o.velocity_std_mps == 0.0f && o.accel_psd_m2_per_s3 == 0.0f;
}

int relieve_zones_holding(const NedPoint& position, const SafetyConfig& safety, ObstacleSet& obstacles) {
  int relieved = 0;
  for (PredictedObstacle& o : obstacles) {
    if (!is_still(o)) continue;
    const float fixed_m = safety.vehicle_radius_m + safety.margin_m;
    const NedPoint r{position.x_m - o.position.x_m, position.y_m - o.position.y_m, position.z_m - o.position.z_m};
    bool holding = false;
    // In the zone's own space (spheroids and columns, zone_space); the map
    // depends on the radii, so the shrink is repeated a few times.
    for (int pass = 0; pass < 4; ++pass) {
      float zone_m = 0.0f;
      const NedPoint q = zone_space(r, o, 0.0f, fixed_m + o.radius_m, safety.sigma_multiplier, &zone_m);
      const float allowed_m = std::sqrt(q.x_m * q.x_m + q.y_m * q.y_m + q.z_m * q.z_m) - kZoneReliefSlack_m;
      if (!(zone_m > allowed_m)) break;
      holding = true;
      float deficit_m = zone_m - allowed_m;
      const float from_radius_m = std::min(deficit_m, o.radius_m);
      o.radius_m -= from_radius_m;
      deficit_m -= from_radius_m;
      if (deficit_m > 0.0f && safety.sigma_multiplier > 0.0f) {
        o.position_std_m = std::max(0.0f, o.position_std_m - deficit_m / safety.sigma_multiplier);
        o.range_std_m = std::max(0.0f, o.range_std_m - deficit_m / safety.sigma_multiplier);
      }
    }
    if (holding) ++relieved;
  }
  return relieved;
}

}  // namespace loom
