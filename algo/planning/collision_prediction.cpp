// Seed 001, section III.3, Algorithm 2 line 2 (collision_prediction.hpp).
#include "algo/planning/collision_prediction.hpp"

#include <algorithm>

namespace loom {

float default_prediction_horizon_s(const VehicleLimits& l) {
  const float v_over_a = l.max_horizontal_speed_mps / std::max(l.max_accel_mps2, 1e-3f);
  return 2.0f * (l.velocity_time_constant_s + 1.5707963f * v_over_a);
}

float default_reactive_time_s(const VehicleLimits& l, float command_latency_s) {
  return command_latency_s + l.velocity_time_constant_s + l.max_horizontal_speed_mps / std::max(l.max_accel_mps2, 1e-3f);
}

CollisionPrediction prediction_from(const Trajectory& trajectory, Span<const PredictedObstacle> obstacles,
                                    const SafetyConfig& safety, const Airspace& airspace) {
  CollisionPrediction p;
  const ConstraintCheck c = check_trajectory(trajectory.span(), obstacles, safety, airspace);
  if (c.ok()) return p;
  p.collision = true;
  p.time_s = c.time_s;
  p.violation = c.violation;
  p.obstacle_index = c.obstacle_index;
  const TrajectorySample& s = trajectory[static_cast<std::size_t>(c.segment_index)];
  p.vehicle_position = s.position;
  return p;
}

CollisionPrediction predict_collision(const VehicleModel& model, const VehicleState& state, const NedPoint& origin,
                                      Span<const NedPoint> references, int first_reference, float speed_mps,
                                      float arrival_radius_m, Span<const PredictedObstacle> obstacles,
                                      const SafetyConfig& safety, const Airspace& airspace, float horizon_s,
                                      Trajectory& scratch) {
  scratch.clear();
  const PathSimResult sim = simulate_path(model, state, 0.0f, origin, references, first_reference, speed_mps,
                                          arrival_radius_m, horizon_s, scratch);
  CollisionPrediction p = prediction_from(scratch, obstacles, safety, airspace);
  p.storage_full = sim.storage_full;
  return p;
}

CollisionPrediction predict_collision_hold(const VehicleModel& model, const VehicleState& state,
                                           const NedVelocity& command, Span<const PredictedObstacle> obstacles,
                                           const SafetyConfig& safety, const Airspace& airspace, float horizon_s,
                                           Trajectory& scratch) {
  scratch.clear();
  const PathSimResult sim = simulate_hold(model, state, 0.0f, command, horizon_s, scratch);
  CollisionPrediction p = prediction_from(scratch, obstacles, safety, airspace);
  p.storage_full = sim.storage_full;
  return p;
}

}  // namespace loom
