// The constraints of seed 001, section III.3 ("1) Dynamic obstacle should
// not enter into UAV's safety zone ... 2) Height limits and a geo-fence,
// must also be enforced"), checked along a simulated trajectory as CL-RRT
// does (Kuwata et al. 2009: "trajectory-wise checking"), with the seed's
// "linear motion model to simulate trajectories of dynamic obstacles".
//
// Obstacle at time t (s, from the problem's "now"): centre c(t) = c0 + v t
// (NED m, m/s), radius r_o, and a position standard deviation that grows as
// the constant-velocity prediction of the tracker (algo/tracking/bearing_ekf.hpp,
// white acceleration of PSD q) does, one axis, no cross terms:
//   sigma(t)^2 = sigma0^2 + (sigma_v t)^2 + q t^3 / 3
// sigma0, sigma_v: the track's position and velocity standard deviations now.
// Safety zone (the constraint): the vehicle centre p(t) must keep
//   |p(t) - c(t)| >= R(t) = r_v + margin + r_o + k sigma(t)
// sigma is applied isotropically (the largest axis' value is the caller's
// to give): a sphere, not the ellipsoid, which is conservative. With a
// line of sight u and a range spread sigma_a (a monocular obstacle: its
// range known to tens of per cent, its bearing to a fraction of a degree)
// the zone is the spheroid of semi-axes R_a = r_v + margin + r_o + k sigma_a
// along u and R_c = r_v + margin + r_o + k sigma_c across it, which
// contains the sphere of radius r_v + margin + r_o swept over the k-sigma
// ellipsoid (a Minkowski sum of a ball and an ellipsoid lies inside the
// ellipsoid of the summed semi-axes). Scaling the relative position's
// component along u by R_c / R_a maps the spheroid onto the sphere of
// radius R_c, and the map is linear, so the continuous chord check below
// holds unchanged in the scaled space. A column (column_half_height_m) is
// scaled once more, vertically, by R_h / c with R_h = kColumnWidening R_c
// and c = kColumnStretch H + R_h, against a sphere of radius R_h.
//
// Continuous check (not only at samples): between two samples the
// vehicle's relative position to a linearly moving obstacle is taken linear,
// r(s) = r0 + s (r1 - r0), s in [0, 1], and the first s with |r(s)| < R is
// solved from the quadratic (closest_approach, first_entry); R is taken at
// the later sample (sigma grows, so that is the larger). The vehicle's true
// path inside a model step is a parabola (constant acceleration): it leaves
// the chord by at most |v1 - v0| dt / 8, which is added to R.
// Height limits: altitude = -z (z down), min_altitude_m <= -z <= max_altitude_m
// with the vehicle radius inside. Geofence: an axis-aligned north/east box,
// the vehicle radius inside. Both are convex, so a chord whose two ends are
// inside (with the parabola bound added) is inside: they are checked at the
// samples. A box rather than a polygon: the RRT samples inside it directly.
#pragma once
#include <cstdint>

#include "algo/planning/vehicle_model.hpp"

namespace loom {

struct PredictedObstacle {
  NedPoint position;     // centre now
  NedVelocity velocity;  // linear motion model
  float radius_m = 0.5f;
  float position_std_m = 0.0f;  // across the line of sight (every axis when it has none)
  float velocity_std_mps = 0.0f;
  float accel_psd_m2_per_s3 = 0.0f;
  // A monocular position is known across the line of sight to the bearing's
  // precision and along it to the range's: line_of_sight_ned is the unit
  // direction from the observer to the obstacle (zero: none, the spread is
  // position_std_m on every axis) and range_std_m the standard deviation
  // along it (replacing position_std_m on that axis; growth as below).
  NedPoint line_of_sight_ned;
  float range_std_m = 0.0f;
  // A vertical column (a pillar, a pole, a tree whose ends the camera did
  // not see): half its height (m) about `position`; 0: a sphere. Its zone
  // is the spheroid below, with the vertical semi-axis kColumnStretch
  // times this and the horizontal ones kColumnWidening times the sphere's:
    // (plus the horizontal semi-axis, so that a short column is no thinner
  // than a sphere): that spheroid holds the cylinder of the zone's radius
  // and this half height (R^2 / a^2 + H^2 / c^2 <= 1 with
  // a = R / sqrt(1 - 1/9), c >= 3 H).
  // The line of sight of a column is horizontal (the caller's).
  float column_half_height_m = 0.0f;
};
inline constexpr float kColumnStretch = 3.0f;
inline constexpr float kColumnWidening = 1.0606602f;  // 1 / sqrt(1 - 1 / 3^2)

NedPoint predicted_position(const PredictedObstacle& o, float t_s);
float predicted_position_std_m(const PredictedObstacle& o, float t_s);
// True when the obstacle has a line of sight and a range spread of its own.
bool has_range_axis(const PredictedObstacle& o);
// The relative position r (vehicle minus obstacle centre) in the space
// where the obstacle's zone at time t is the sphere of radius *radius_m
// (the spheroid scalings above; identity for a plain sphere). `base_m`:
// the zone's radius before the spread (r_v + margin + r_o, and the bow).
NedPoint zone_space(const NedPoint& r, const PredictedObstacle& o, float t_s, float base_m, float sigma_multiplier,
                    float* radius_m);
// The standard deviation along the line of sight at t (s): range_std_m
// grown as predicted_position_std_m grows position_std_m.
float predicted_range_std_m(const PredictedObstacle& o, float t_s);

struct SafetyConfig {
  float vehicle_radius_m = 0.3f;  // a 0.5 m-class multirotor with props
  float margin_m = 0.5f;          // tracking error and the wake of the other
  float sigma_multiplier = 2.0f;  // k: 2 sigma, ~95 % per axis
};

struct Airspace {
  float min_altitude_m = 2.0f;  // above the take-off point (-z)
  float max_altitude_m = 60.0f;
  float north_min_m = -200.0f, north_max_m = 200.0f;
  float east_min_m = -200.0f, east_max_m = 200.0f;
};

enum class Violation : std::uint8_t { kNone, kObstacle, kAltitude, kGeofence };
const char* to_string(Violation v);

struct ConstraintCheck {
  Violation violation = Violation::kNone;
  float time_s = 0.0f;      // first time the constraint is broken
  int obstacle_index = -1;  // kObstacle: which one
  int segment_index = -1;   // samples [i, i+1]
  bool ok() const { return violation == Violation::kNone; }
};

// Closest approach of r(s) = r0 + s (r1 - r0) to the origin, s in [0, 1]:
// the distance (m) and s.
struct Approach {
  float s = 0.0f;
  float distance_m = 0.0f;
};
Approach closest_approach(const NedPoint& r0, const NedPoint& r1);
// The first s in [0, 1] with |r(s)| < radius_m, or -1 when none.
float first_entry(const NedPoint& r0, const NedPoint& r1, float radius_m);

bool inside_airspace(const NedPoint& p, const Airspace& a, float inset_m);

ConstraintCheck check_trajectory(Span<const TrajectorySample> samples, Span<const PredictedObstacle> obstacles,
                                 const SafetyConfig& safety, const Airspace& airspace);

using ObstacleSet = FixedVector<PredictedObstacle, cap::kMaxPlanningObstacles>;
// The kMaxPlanningObstacles with the smallest clearance now
// (|c0 - p| - r_o) into out, ties by input order; returns how many were
// dropped (the caller counts them).
int select_nearest_obstacles(Span<const PredictedObstacle> in, const NedPoint& position, ObstacleSet& out);

// No velocity, no velocity or acceleration uncertainty: a still obstacle
// (the frontal detector's, or a remembered one: planning_obstacles.hpp).
bool is_still(const PredictedObstacle& o);

// A still obstacle whose safety zone already holds the vehicle: its zone, R0 = r_v + margin
// + r_o + k sigma0, is larger than the distance d to its centre. That is
// no collision (the vehicle flies; the zone is the margins and the
// obstacle's position uncertainty, a frontal detection's range error among
// them), but every trajectory, the hover included, would violate it from
// its first sample, so neither Algorithm 1 nor 2 could find a way out and
// the reactive action would repeat for as long as the obstacle is known.
// Its zone is shrunk to d - kZoneReliefSlack_m (r_o first, then sigma0):
// a plan may then not bring the vehicle any closer than it is. A moving
// obstacle is left alone (the reactive action is for it). Returns how many
// were shrunk.
inline constexpr float kZoneReliefSlack_m = 0.05f;
int relieve_zones_holding(const NedPoint& position, const SafetyConfig& safety, ObstacleSet& obstacles);

}  // namespace loom
