// Seed 001, section III.3: the closed-loop prediction model (vehicle_model.hpp).
#include "algo/planning/vehicle_model.hpp"

#include <algorithm>
#include <cmath>

namespace loom {

namespace {

float norm3(float x, float y, float z) { return std::sqrt(x * x + y * y + z * z); }

}  // namespace

float distance_m(const NedPoint& a, const NedPoint& b) { return norm3(a.x_m - b.x_m, a.y_m - b.y_m, a.z_m - b.z_m); }

VehicleModel VehicleModel::make(const VehicleLimits& limits, const GuidanceConfig& guidance, float step_s) {
  VehicleModel m;
  m.limits = limits;
  m.guidance = guidance;
  m.step_s = step_s;
  const float tau = std::max(limits.velocity_time_constant_s, 1e-3f);
  m.lag_blend = 1.0f - std::exp(-step_s / tau);
  m.max_dv_per_step_mps = limits.max_accel_mps2 * step_s;
  return m;
}

NedVelocity limit_velocity_command(const NedVelocity& c, const VehicleLimits& limits) {
  float scale = 1.0f;
  const float h = std::sqrt(c.vx_mps * c.vx_mps + c.vy_mps * c.vy_mps);
  if (h > limits.max_horizontal_speed_mps) scale = std::min(scale, limits.max_horizontal_speed_mps / h);
  if (c.vz_mps < -limits.max_climb_rate_mps) scale = std::min(scale, limits.max_climb_rate_mps / -c.vz_mps);
  if (c.vz_mps > limits.max_descent_rate_mps) scale = std::min(scale, limits.max_descent_rate_mps / c.vz_mps);
  return NedVelocity{c.vx_mps * scale, c.vy_mps * scale, c.vz_mps * scale};
}

VehicleState step_vehicle(const VehicleModel& model, const VehicleState& s, const NedVelocity& command) {
  const NedVelocity vc = limit_velocity_command(command, model.limits);
  float dx = model.lag_blend * (vc.vx_mps - s.velocity.vx_mps);
  float dy = model.lag_blend * (vc.vy_mps - s.velocity.vy_mps);
  float dz = model.lag_blend * (vc.vz_mps - s.velocity.vz_mps);
  const float n = norm3(dx, dy, dz);
  if (n > model.max_dv_per_step_mps) {
    const float k = model.max_dv_per_step_mps / n;
    dx *= k;
    dy *= k;
    dz *= k;
  }
  VehicleState next;
  next.velocity = NedVelocity{s.velocity.vx_mps + dx, s.velocity.vy_mps + dy, s.velocity.vz_mps + dz};
  const float half = 0.5f * model.step_s;
  next.position = NedPoint{s.position.x_m + half * (s.velocity.vx_mps + next.velocity.vx_mps),
                           s.position.y_m + half * (s.velocity.vy_mps + next.velocity.vy_mps),
                           s.position.z_m + half * (s.velocity.vz_mps + next.velocity.vz_mps)};
  return next;
}

NedVelocity pursuit_command(const VehicleModel& model, const VehicleState& state, const NedPoint& a,
                            const NedPoint& b, float speed_mps) {
  const NedPoint& p = state.position;
  const float speed_now =
      norm3(state.velocity.vx_mps, state.velocity.vy_mps, state.velocity.vz_mps);
  const float lookahead_m = std::max(model.guidance.lookahead_min_m, model.guidance.lookahead_time_s * speed_now);
  NedPoint carrot = b;
  const float dx = b.x_m - a.x_m, dy = b.y_m - a.y_m, dz = b.z_m - a.z_m;
  const float len = norm3(dx, dy, dz);
  if (len > 1e-6f && distance_m(p, b) > lookahead_m) {
    const float ux = dx / len, uy = dy / len, uz = dz / len;
    const float along = (p.x_m - a.x_m) * ux + (p.y_m - a.y_m) * uy + (p.z_m - a.z_m) * uz;
    const float s = std::min(std::max(along, 0.0f) + lookahead_m, len);
    carrot = NedPoint{a.x_m + ux * s, a.y_m + uy * s, a.z_m + uz * s};
  }
  const float ex = carrot.x_m - p.x_m, ey = carrot.y_m - p.y_m, ez = carrot.z_m - p.z_m;
  const float n = norm3(ex, ey, ez);
  if (n < 1e-6f) return NedVelocity{};
  const float k = speed_mps / n;
  return limit_velocity_command(NedVelocity{ex * k, ey * k, ez * k}, model.limits);
}

EdgeResult simulate_edge(const VehicleModel& model, const EdgeRequest& r, Trajectory& out) {
  EdgeResult e;
  if (out.empty()) out.push_back(TrajectorySample{r.start_time_s, r.start.position, r.start.velocity});
  e.first_sample = static_cast<int>(out.size()) - 1;
  const int max_steps = static_cast<int>(std::ceil(std::max(r.max_duration_s, 0.0f) / model.step_s));
  VehicleState s = r.start;
  int k = 0;
  for (;; ++k) {
    if (distance_m(s.position, r.reference) <= r.arrival_radius_m) {
      e.reached = true;
      break;
    }
    if (k >= max_steps) break;
    const VehicleState next = step_vehicle(model, s, pursuit_command(model, s, r.segment_start, r.reference, r.speed_mps));
    const float t = r.start_time_s + static_cast<float>(k + 1) * model.step_s;
    if (!out.push_back(TrajectorySample{t, next.position, next.velocity})) {
      e.storage_full = true;
      break;
    }
    e.length_m += distance_m(s.position, next.position);
    s = next;
  }
  e.end = s;
  e.end_time_s = r.start_time_s + static_cast<float>(k) * model.step_s;
  return e;
}

PathSimResult simulate_path(const VehicleModel& model, const VehicleState& start, float start_time_s,
                            const NedPoint& origin, Span<const NedPoint> refs, int first_reference, float speed_mps,
                            float arrival_radius_m, float end_time_s, Trajectory& out) {
  PathSimResult p;
  p.end = start;
  p.end_time_s = start_time_s;
  if (out.empty()) out.push_back(TrajectorySample{start_time_s, start.position, start.velocity});
  const int n = static_cast<int>(refs.size());
  for (int i = std::max(first_reference, 0); i < n; ++i) {
    const float remaining_s = end_time_s - p.end_time_s;
    if (remaining_s <= 0.0f) break;
    EdgeRequest r;
    r.start = p.end;
    r.start_time_s = p.end_time_s;
    r.segment_start = i == 0 ? origin : refs[static_cast<std::size_t>(i - 1)];
    r.reference = refs[static_cast<std::size_t>(i)];
    r.speed_mps = speed_mps;
    r.arrival_radius_m = arrival_radius_m;
    r.max_duration_s = remaining_s;
    const EdgeResult e = simulate_edge(model, r, out);
    p.length_m += e.length_m;
    p.end = e.end;
    p.end_time_s = e.end_time_s;
    if (e.storage_full) {
      p.storage_full = true;
      break;
    }
    if (!e.reached) break;
    ++p.references_reached;
  }
  p.reached_end = std::max(first_reference, 0) + p.references_reached >= n;
  return p;
}

PathSimResult simulate_hold(const VehicleModel& model, const VehicleState& start, float start_time_s,
                            const NedVelocity& command, float end_time_s, Trajectory& out) {
  PathSimResult p;
  if (out.empty()) out.push_back(TrajectorySample{start_time_s, start.position, start.velocity});
  VehicleState s = start;
  int k = 0;
  while (start_time_s + static_cast<float>(k) * model.step_s < end_time_s) {
    const VehicleState next = step_vehicle(model, s, command);
    if (!out.push_back(TrajectorySample{start_time_s + static_cast<float>(k + 1) * model.step_s, next.position,
                                        next.velocity})) {
      p.storage_full = true;
      break;
    }
    p.length_m += distance_m(s.position, next.position);
    s = next;
    ++k;
  }
  p.end = s;
  p.end_time_s = start_time_s + static_cast<float>(k) * model.step_s;
  p.reached_end = !p.storage_full;
  return p;
}

}  // namespace loom
