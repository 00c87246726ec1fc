// The decision under uncertainty (algo/planning/collision_probability.hpp):
// the closed-form ball and disc probabilities against Monte Carlo draws,
// the trajectory's risk at the closest approach; and the zones the spread
// shapes (predicted_obstacle.hpp): the line-of-sight spheroid and the
// column, and the frontal obstacle that becomes one (planning_obstacles.hpp).
#include <doctest/doctest.h>

#include <cmath>

#include "algo/common/park_miller.hpp"
#include "algo/planning/collision_probability.hpp"
#include "algo/planning/planning_obstacles.hpp"

using namespace loom;

namespace {

// A standard normal from two uniforms (Box-Muller), deterministic.
double normal(ParkMiller& rng) {
  const double u1 = std::max(1e-12, static_cast<double>(rng.next()) / 2147483647.0);
  const double u2 = static_cast<double>(rng.next()) / 2147483647.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// The fraction of N(d e_x, s^2 I) draws within R (dims 2 or 3).
double monte_carlo(int dims, double d, double R, double s, int draws) {
  ParkMiller rng = ParkMiller::seeded(12345);
  int inside = 0;
  for (int i = 0; i < draws; ++i) {
    double r2 = 0.0;
    for (int k = 0; k < dims; ++k) {
      const double x = (k == 0 ? d : 0.0) + s * normal(rng);
      r2 += x * x;
    }
    if (r2 < R * R) ++inside;
  }
  return static_cast<double>(inside) / draws;
}

TrajectorySample sample(float t, float x, float y, float z) { return TrajectorySample{t, NedPoint{x, y, z}, {}}; }

}  // namespace

TEST_CASE("collision probability: the ball and the disc in closed form agree with draws") {
  const int draws = 200000;  // 1-sigma error of a fraction p: sqrt(p (1 - p) / N) <= 0.0011
  for (double d : {0.0, 0.5, 1.0, 2.5, 6.0})
    for (double s : {0.2, 1.0, 3.0}) {
      CAPTURE(d);
      CAPTURE(s);
      const double R = 0.8;
      CHECK(probability_inside_ball(float(d), float(R), float(s)) ==
            doctest::Approx(monte_carlo(3, d, R, s, draws)).epsilon(0.005).scale(1.0));
      CHECK(probability_inside_disc(float(d), float(R), float(s)) ==
            doctest::Approx(monte_carlo(2, d, R, s, draws)).epsilon(0.005).scale(1.0));
    }
  // The limits: no spread is a yes or a no; the disc holds at least the ball.
  CHECK(probability_inside_ball(0.5f, 0.8f, 0.0f) == 1.0f);
  CHECK(probability_inside_disc(1.0f, 0.8f, 0.0f) == 0.0f);
  CHECK(probability_inside_disc(1.0f, 0.8f, 0.7f) >= probability_inside_ball(1.0f, 0.8f, 0.7f));
}

TEST_CASE("collision probability: a trajectory's risk is read at the closest approach of the means") {
  // The vehicle flies north at 2 m/s along y = 0; the obstacle stands at (6, 0.5, 0).
  Trajectory t;
  for (int i = 0; i <= 40; ++i) REQUIRE(t.push_back(sample(0.1f * i, 0.2f * i, 0.0f, 0.0f)));
  PredictedObstacle o;
  o.position = NedPoint{6.0f, 0.5f, 0.0f};
  o.radius_m = 0.2f;
  o.position_std_m = 0.3f;
  const CollisionRisk near = collision_risk(t.span(), o, 0.8f);
  CHECK(near.time_s == doctest::Approx(3.0f));
  CHECK(near.distance_m == doctest::Approx(0.5f).epsilon(0.01));
  // It sweeps through the cloud: the disc reading, R = 0.8 + 0.2.
  CHECK(near.probability == doctest::Approx(probability_inside_disc(0.5f, 1.0f, 0.3f)));
  CHECK(near.probability > 0.9f);
  // The same obstacle 3 m to the side: unlikely, however wide the 2-sigma zone.
  o.position.y_m = 3.0f;
  o.position_std_m = 1.2f;
  const CollisionRisk side = collision_risk(t.span(), o, 0.8f);
  CHECK(side.probability < 0.1f);
  CHECK(side.probability > 0.0f);
  // A spread along the line of sight (north) does not move it sideways: less likely still.
  o.line_of_sight_ned = NedPoint{1.0f, 0.0f, 0.0f};
  o.range_std_m = 1.2f;
  o.position_std_m = 0.1f;
  CHECK(collision_risk(t.span(), o, 0.8f).probability < side.probability * 0.01f);
  // A hover next to a still obstacle: no sweep, the ball.
  Trajectory hover;
  for (int i = 0; i <= 10; ++i) REQUIRE(hover.push_back(sample(0.1f * i, 0.0f, 0.0f, 0.0f)));
  PredictedObstacle still;
  still.position = NedPoint{1.0f, 0.0f, 0.0f};
  still.radius_m = 0.2f;
  still.position_std_m = 0.5f;
  CHECK(collision_risk(hover.span(), still, 0.8f).probability ==
        doctest::Approx(probability_inside_ball(1.0f, 1.0f, 0.5f)));
}

TEST_CASE("zones: a line-of-sight spread is a spheroid, thin across, long along") {
  SafetyConfig safety;  // 0.3 + 0.5, k = 2
  PredictedObstacle o;
  o.position = NedPoint{10.0f, 0.0f, -10.0f};
  o.radius_m = 0.2f;
  o.position_std_m = 0.1f;  // across: R_c = 1.0 + 0.2 = 1.2 m
  o.line_of_sight_ned = NedPoint{1.0f, 0.0f, 0.0f};
  o.range_std_m = 2.0f;  // along: R_a = 1.0 + 4.0 = 5.0 m
  // Passing 1.5 m to the side is clear; a sphere of the range's spread would not be.
  Trajectory pass;
  for (int i = 0; i <= 20; ++i) REQUIRE(pass.push_back(sample(0.1f * i, 5.0f + 0.5f * i, 1.5f, -10.0f)));
  CHECK(check_trajectory(pass.span(), Span<const PredictedObstacle>(&o, 1), safety, Airspace{}).ok());
  PredictedObstacle sphere = o;
  sphere.position_std_m = 2.0f;
  sphere.range_std_m = 0.0f;
  CHECK_FALSE(check_trajectory(pass.span(), Span<const PredictedObstacle>(&sphere, 1), safety, Airspace{}).ok());
  // Along the line of sight the zone reaches 5 m: 5.5 m short of it is clear, 4.5 m is not.
  const TrajectorySample short_of[] = {sample(0.0f, 4.5f, 0.0f, -10.0f)};
  const TrajectorySample inside[] = {sample(0.0f, 5.5f, 0.0f, -10.0f)};
  CHECK(check_trajectory(Span<const TrajectorySample>(short_of, 1), Span<const PredictedObstacle>(&o, 1), safety,
                         Airspace{}).ok());
  CHECK_FALSE(check_trajectory(Span<const TrajectorySample>(inside, 1), Span<const PredictedObstacle>(&o, 1), safety,
                               Airspace{}).ok());
}

TEST_CASE("zones: a column cannot be flown over, and is no wider than its zone's widening") {
  SafetyConfig safety;
  PredictedObstacle o;
  o.position = NedPoint{10.0f, 0.0f, -6.0f};
  o.radius_m = 0.4f;  // R = 1.2 m, R_h = 1.27 m
  o.column_half_height_m = 20.0f;
  // 8 m above its centre (a sphere would be long cleared), over it: inside.
  const TrajectorySample over[] = {sample(0.0f, 10.0f, 0.0f, -14.0f)};
  CHECK_FALSE(check_trajectory(Span<const TrajectorySample>(over, 1), Span<const PredictedObstacle>(&o, 1), safety,
                               Airspace{}).ok());
  PredictedObstacle sphere = o;
  sphere.column_half_height_m = 0.0f;
  CHECK(check_trajectory(Span<const TrajectorySample>(over, 1), Span<const PredictedObstacle>(&sphere, 1), safety,
                         Airspace{}).ok());
  // At its height, 1.3 m beside it is clear (R_h = 1.27 m), 1.2 m is not.
  const TrajectorySample beside[] = {sample(0.0f, 10.0f, 1.3f, -6.0f)};
  const TrajectorySample touching[] = {sample(0.0f, 10.0f, 1.2f, -6.0f)};
  CHECK(check_trajectory(Span<const TrajectorySample>(beside, 1), Span<const PredictedObstacle>(&o, 1), safety,
                         Airspace{}).ok());
  CHECK_FALSE(check_trajectory(Span<const TrajectorySample>(touching, 1), Span<const PredictedObstacle>(&o, 1), safety,
                               Airspace{}).ok());
  // The vehicle inside a still column's zone: relieved to its distance (the planner can leave).
  ObstacleSet set;
  REQUIRE(set.push_back(o));
  CHECK(relieve_zones_holding(NedPoint{10.0f, 1.0f, -6.0f}, safety, set) == 1);
  const TrajectorySample here[] = {sample(0.0f, 10.0f, 1.0f, -6.0f)};
  CHECK(check_trajectory(Span<const TrajectorySample>(here, 1), set.span(), safety, Airspace{}).ok());
}

TEST_CASE("frontal obstacle: a box whose free zone above or below is too narrow to pass is a column") {
  PinholeIntrinsics camera;
  camera.fx_px = camera.fy_px = 266.0;
  camera.cx_px = 160.0;
  camera.cy_px = 120.0;
  VehicleState state;
  state.valid = true;
  state.position = NedPoint{0.0f, 0.0f, -6.0f};
  state.velocity = NedVelocity{2.0f, 0.0f, 0.0f};
  ExpansionResult r;
  r.obstacle = true;
  r.ttc_s = 1.5;  // 3 m at 2 m/s
  r.roi = PixelRect{0, 0, 320, 240};
  r.obstacle_box = BoundingBox{140.0f, 20.0f, 180.0f, 230.0f};
  r.zones = free_zones(r.obstacle_box, 320.0f, 240.0f);  // up 20 px, down 10 px: 0.23 m and 0.11 m at 3 m
  const PlanningObstacleConfig config;
  PredictedObstacle o;
  REQUIRE(frontal_static_obstacle(r, state, camera, config, &o));
  CHECK(o.column_half_height_m == config.frontal_column_half_height_m);
  CHECK(o.line_of_sight_ned.z_m == 0.0f);
  CHECK(o.range_std_m == doctest::Approx(config.frontal_range_std_fraction * 3.0f).epsilon(0.01));
  CHECK(o.position_std_m == doctest::Approx(config.frontal_bearing_std_rad * 3.0f).epsilon(0.01));
  // A small box in the middle with room above and below: a spheroid.
  r.ttc_s = 4.0;  // 8 m
  r.obstacle_box = BoundingBox{140.0f, 100.0f, 180.0f, 140.0f};
  r.zones = free_zones(r.obstacle_box, 320.0f, 240.0f);  // 100 px = 3 m each at 8 m
  REQUIRE(frontal_static_obstacle(r, state, camera, config, &o));
  CHECK(o.column_half_height_m == 0.0f);
  CHECK(has_range_axis(o));
}
