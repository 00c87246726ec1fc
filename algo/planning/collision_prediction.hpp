// Algorithm 2 line 2 of seed 001, section III.3 (after Kuwata et al. 2009):
// "Predict the collision up to a time horizon dt_m" by simulating the
// vehicle's closed loop (vehicle_model.hpp) along the committed path and
// checking the simulated trajectory against the constraints
// (predicted_obstacle.hpp) with the obstacles' linear motion.
//
// The seed: "dt_m is determined by the time needed to make a turning
// movement for the UAV to avoid collision". Here (default_prediction_horizon_s):
//   t_turn = tau + (pi / 2) v_max / a_max
// the lag, then a quarter turn at the acceleration bound (a circle of radius
// v^2 / a flown at v takes (pi/2) v / a for 90 degrees); the horizon is twice
// that: the obstacle keeps closing while we turn, and a plan must be made
// and checked before the turn starts. Default limits: 2 (0.4 + 1.57 * 2) = 7.1 s.
// The "collision location is close to the start location" test of line 4 is
// read in time (default_reactive_time_s): closer than the time to stop,
//   t_stop = latency + tau + v_max / a_max
// a planned turn can no longer help, and the reactive action is taken.
#pragma once
#include "algo/planning/predicted_obstacle.hpp"

namespace loom {

float default_prediction_horizon_s(const VehicleLimits& limits);
float default_reactive_time_s(const VehicleLimits& limits, float command_latency_s);

struct CollisionPrediction {
  bool collision = false;
  float time_s = 0.0f;       // first violation time (from now)
  Violation violation = Violation::kNone;
  int obstacle_index = -1;
  NedPoint vehicle_position;  // where the vehicle is predicted then
  bool storage_full = false;  // the horizon did not fit the trajectory (checked up to its end)
};

// The committed path (origin, references from first_reference), flown at
// speed_mps from state, to horizon_s; scratch is the caller's storage (the
// simulated trajectory is left in it).
CollisionPrediction predict_collision(const VehicleModel& model, const VehicleState& state, const NedPoint& origin,
                                      Span<const NedPoint> references, int first_reference, float speed_mps,
                                      float arrival_radius_m, Span<const PredictedObstacle> obstacles,
                                      const SafetyConfig& safety, const Airspace& airspace, float horizon_s,
                                      Trajectory& scratch);
// The same for a held setpoint (no committed path: a hover, a reactive climb).
CollisionPrediction predict_collision_hold(const VehicleModel& model, const VehicleState& state,
                                           const NedVelocity& command, Span<const PredictedObstacle> obstacles,
                                           const SafetyConfig& safety, const Airspace& airspace, float horizon_s,
                                           Trajectory& scratch);
// The first violation of a simulated trajectory as a prediction.
CollisionPrediction prediction_from(const Trajectory& trajectory, Span<const PredictedObstacle> obstacles,
                                    const SafetyConfig& safety, const Airspace& airspace);

}  // namespace loom
