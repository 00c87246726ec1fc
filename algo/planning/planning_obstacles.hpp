// The plan task's obstacles (docs/planning.md, section 9): the list of
// PredictedObstacle (algo/planning/predicted_obstacle.hpp) the execution
// loop checks against, built by small adapters so that the source can be
// swapped without touching the plan task:
//
// - frontal_static_obstacle: the size-expansion detector's frontal
//   obstacle (seed 000, Algorithm 1's Obs) as a static sphere in front of
//   the vehicle. Range Z = closing speed * TTC (as the navigator sizes its
//   sidestep, docs/avoidance.md), direction through the obstacle box's
//   centre, radius from the box's extent at that range: the part of the ROI
//   the free zones of Eq. 8-9 do not cover. Its spread: along the ray (the
//   TTC's) and across it (the bearing's), PredictedObstacle's line of sight.
// - states_to_obstacles: the world-frame states of the reported tracks
//   (algo/tracking/obstacle_state_estimator, docs/obstacle-state.md) as
//   spheres of the estimated size moving at the estimated velocity, their
//   position standard deviations along the line of sight (the range's) and
//   across it, the velocity's, from the states' covariances.
// - tracks_to_obstacles (the interim adapter, kept selectable): each reported
//   track of seed 001 III.2 as a sphere on the bearing through its box
//   centre at a range from its time to contact times the vehicle's closing
//   speed along that bearing, or, when it is not closing, from a size prior
//   (range = prior_size_m * f / box size); velocity from the range rate
//   and the image velocity plus the vehicle's own; generous, fixed
//   standard deviations.
// - PlanningObstacleSource: an outside source that replaces the track
//   adapter (the simulator's --truth-tracks fills it from the true
//   intruder states).
// No heap, no clocks (times are the caller's). Pure (algo/): it moved here
// from firmware once it took core/'s VehicleState instead of the HAL's.
#pragma once
#include <cstddef>
#include <cstdint>

#include "algo/avoidance/obstacle_list.hpp"
#include "algo/common/camera_roi.hpp"
#include "algo/expansion/expansion_result.hpp"
#include "algo/planning/predicted_obstacle.hpp"
#include "algo/tracking/obstacle_state_estimator.hpp"
#include "core/vehicle_state.hpp"

namespace loom {

// Where the plan task takes the moving obstacles from, when no outside
// source is plugged in.
enum class TrackObstacleSource : std::uint8_t {
  kStateEstimator,  // states_to_obstacles (the default)
  kInterimAdapter,  // tracks_to_obstacles
};

struct PlanningObstacleConfig {
  TrackObstacleSource track_source = TrackObstacleSource::kStateEstimator;
  // Frontal obstacle: range limits (m) and the speed below which TTC gives
  // no range (m/s); the range then is default_frontal_range_m.
  float min_frontal_range_m = 1.0f;
  float max_frontal_range_m = 15.0f;
  float default_frontal_range_m = 3.0f;
  float min_closing_speed_mps = 0.3f;
  float min_frontal_radius_m = 0.3f;
  // The frontal obstacle's position uncertainty: along its ray a fraction
  // of its range (the TTC's error), across it an angle times the range
  // (the keypoint hull's centre moves by a few pixels between frames: 0.02
  // rad is 5 px at the 266 px focal length of a 62 deg ROI in 320 px).
  float frontal_range_std_fraction = 0.2f;
  float frontal_bearing_std_rad = 0.02f;
  // The obstacle is taken to go on beyond the ROI's top or bottom when the
  // free zone there (Eq. 9, at the obstacle's range) is narrower than a gap
  // the vehicle flies through (its 0.58 m width and the 0.5 m margin on
  // each side): the camera did not see its end, so it becomes a column of
  // frontal_column_half_height_m about the detection (taller than the
  // airspace a small drone uses around it: over or under is no way out).
  float frontal_min_passage_m = 1.6f;
  float frontal_column_half_height_m = 20.0f;
  // Tracks (interim): the size of a small drone, the range limits, the
  // uncertainties the adapter admits to.
  float track_size_prior_m = 0.5f;
  float min_track_range_m = 1.0f;
  float max_track_range_m = 40.0f;
  float track_range_std_fraction = 0.3f;
  float track_velocity_std_mps = 1.5f;
  float track_accel_psd_m2_per_s3 = 1.0f;
  float min_track_radius_m = 0.15f;  // a state's sphere is never smaller (a small drone's arm)
  // Which states are moving obstacles for the planner (docs/planning.md,
  // section 10): one whose speed over ground exceeds moving_speed_sigmas
  // times its velocity's spread (the RMS of its covariance's axes; 2: 95 %).
  // A state consistent with standing still is a still object, which the
  // frontal detector's remembered obstacles stand for (the two methods'
  // division of labour: seed 000 sees what the vehicle closes on, seed 001
  // what moves); a state just born has the prior's zero velocity and its
  // spread, so it is one of them until its boxes say otherwise. Optionally
  // (measured_velocity_fraction > 0) the spread must also be below that
  // fraction of the class's speed prior (the report's prior_speed_std_mps):
  // off, because a head-on intruder's velocity along the line of sight
  // stays uncertain while it closes (that rule hid 1 in 28 encounters'
  // intruders until too late, docs/planning.md section 10). 0 for the
  // sigmas: every measured state is an obstacle.
  float measured_velocity_fraction = 0.0f;
  float moving_speed_sigmas = 2.0f;
};

// Fills up to `capacity` obstacles at the tick's time; returns how many.
class PlanningObstacleSource {
 public:
  virtual ~PlanningObstacleSource() = default;
  virtual std::size_t fill(double t_s, const VehicleState& state, PredictedObstacle* out,
                           std::size_t capacity) = 0;
};

// The unit direction (NED) of the ray through full-image pixel (u, v) from
// a camera on the body x axis (camera z = body x, x = body y, y = body z),
// body attitude ZYX Euler (yaw, pitch, roll).
NedPoint camera_ray_ned(const PinholeIntrinsics& camera, float u_px, float v_px, const VehicleState& state);

// False when the result carries no obstacle (or the state is invalid).
bool frontal_static_obstacle(const ExpansionResult& r, const VehicleState& state, const PinholeIntrinsics& camera,
                             const PlanningObstacleConfig& config, PredictedObstacle* out);

// The estimator's states into out[0..capacity); returns how many. Radius
// half the estimated size (at least min_track_radius_m); position standard
// deviation the RMS of the position covariance's axes, velocity likewise;
// the acceleration density of track_accel_psd_m2_per_s3. States not yet
// measured by a box are left out.
std::size_t states_to_obstacles(const ObstacleStateReports& states, const PlanningObstacleConfig& config,
                                PredictedObstacle* out, std::size_t capacity);
// The rule above for one state.
bool is_moving_obstacle(const ObstacleStateReport& state, const PlanningObstacleConfig& config);

// The tracks of `list` (not its frontal entry) into out[0..capacity); returns how many.
std::size_t tracks_to_obstacles(const ObstacleList& list, const VehicleState& state,
                                const PinholeIntrinsics& camera, const PlanningObstacleConfig& config,
                                PredictedObstacle* out, std::size_t capacity);

}  // namespace loom
