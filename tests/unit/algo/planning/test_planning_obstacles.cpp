// The plan task's adapter from the tracks' world-frame states
// (algo/planning/planning_obstacles.hpp, states_to_obstacles): a state becomes a
// sphere of half its size, moving at its velocity, with its position
// spread along the line of sight and across it and the RMS of its velocity
// covariance; unmeasured, non-finite, prior-only and still states are
// left out and the capacity is kept.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "algo/planning/planning_obstacles.hpp"

namespace {
loom::ObstacleStateReport state(double north_m, double size_m) {
  loom::ObstacleStateReport r;
  r.position_ned_m = Eigen::Vector3d(north_m, 2.0, -6.0);
  r.relative_position_ned_m = Eigen::Vector3d(north_m, 0.0, 0.0);  // the vehicle at (0, 2, -6): due north
  r.velocity_ned_mps = Eigen::Vector3d(-3.0, 0.5, 0.0);
  r.position_covariance_ned_m2 = Eigen::Vector3d(4.0, 1.0, 1.0).asDiagonal();  // RMS 1.41 m
  r.velocity_covariance_ned_m2ps2 = Eigen::Vector3d(0.75, 0.75, 0.75).asDiagonal();
  r.size_m = size_m;
  r.bearing_updates = 3;
  r.prior_speed_std_mps = 2.0;  // the drone class's
  return r;
}
}  // namespace

TEST_CASE("planning obstacles: the tracks' states become spheres with their covariances' spread") {
  loom::ObstacleStateReports states;
  REQUIRE(states.push_back(state(20.0, 0.8)));
  loom::ObstacleStateReport unmeasured = state(10.0, 0.5);
  unmeasured.bearing_updates = 0;
  REQUIRE(states.push_back(unmeasured));
  loom::ObstacleStateReport broken = state(12.0, 0.5);
  broken.position_ned_m.x() = std::numeric_limits<double>::quiet_NaN();
  REQUIRE(states.push_back(broken));
  REQUIRE(states.push_back(state(30.0, 0.1)));  // smaller than the floor radius

  const loom::PlanningObstacleConfig config;
  loom::PredictedObstacle out[4];
  REQUIRE(loom::states_to_obstacles(states, config, out, 4) == 2);
  CHECK(out[0].position.x_m == doctest::Approx(20.0));
  CHECK(out[0].velocity.vx_mps == doctest::Approx(-3.0));
  CHECK(out[0].radius_m == doctest::Approx(0.4));
  // Due north: the north variance (4) is the range's, east and down (1, 1) the bearing's.
  CHECK(out[0].range_std_m == doctest::Approx(2.0));
  CHECK(out[0].position_std_m == doctest::Approx(1.0));
  CHECK(out[0].line_of_sight_ned.x_m == doctest::Approx(1.0));
  CHECK(loom::has_range_axis(out[0]));
  CHECK(out[0].velocity_std_mps == doctest::Approx(std::sqrt(0.75)));
  CHECK(out[0].accel_psd_m2_per_s3 == doctest::Approx(config.track_accel_psd_m2_per_s3));
  CHECK(out[1].position.x_m == doctest::Approx(30.0));
  CHECK(out[1].radius_m == doctest::Approx(config.min_track_radius_m));
  // The capacity is kept.
  CHECK(loom::states_to_obstacles(states, config, out, 1) == 1);
}

TEST_CASE("planning obstacles: a state is a moving obstacle once its speed stands out of its spread") {
  const loom::PlanningObstacleConfig config;  // 2 sigmas, the prior rule off
  loom::ObstacleStateReport r = state(20.0, 0.5);
  CHECK(loom::is_moving_obstacle(r, config));  // 3.04 m/s against 0.87 m/s of spread
  // A state just born: the prior's zero velocity and 2 m/s of spread.
  loom::ObstacleStateReport born = r;
  born.velocity_ned_mps = Eigen::Vector3d::Zero();
  born.velocity_covariance_ned_m2ps2 = Eigen::Vector3d(4.0, 4.0, 4.0).asDiagonal();
  CHECK_FALSE(loom::is_moving_obstacle(born, config));
  // A head-on intruder whose velocity is still uncertain (1.3 m/s of spread, over
  // half the 2 m/s prior) but clearly moving (4.5 m/s): an obstacle; with the
  // prior rule on (0.5 of the prior) it would not be.
  loom::ObstacleStateReport head_on = r;
  head_on.velocity_ned_mps = Eigen::Vector3d(-4.5, 0.0, 0.0);
  head_on.velocity_covariance_ned_m2ps2 = Eigen::Vector3d(1.69, 1.69, 1.69).asDiagonal();
  CHECK(loom::is_moving_obstacle(head_on, config));
  loom::PlanningObstacleConfig prior_rule = config;
  prior_rule.measured_velocity_fraction = 0.5f;
  CHECK_FALSE(loom::is_moving_obstacle(head_on, prior_rule));
  // Measured, but consistent with standing still (a pillar's track): left to the frontal detector.
  loom::ObstacleStateReport still = r;
  still.velocity_ned_mps = Eigen::Vector3d(0.8, 0.5, 0.0);  // 0.94 m/s < 2 x 0.87
  CHECK_FALSE(loom::is_moving_obstacle(still, config));
  // Both rules off: every measured state.
  loom::PlanningObstacleConfig all = config;
  all.measured_velocity_fraction = 0.0f;
  all.moving_speed_sigmas = 0.0f;
  CHECK(loom::is_moving_obstacle(born, all));
  CHECK(loom::is_moving_obstacle(still, all));
  loom::ObstacleStateReports states;
  REQUIRE(states.push_back(born));
  REQUIRE(states.push_back(still));
  REQUIRE(states.push_back(r));
  loom::PredictedObstacle out[3];
  CHECK(loom::states_to_obstacles(states, config, out, 3) == 1);
  CHECK(loom::states_to_obstacles(states, all, out, 3) == 3);
}
