// Seed 000 (size-expansion obstacle detection and avoidance), section 4:
// Algorithm 3 (choose the maneuver from the free zones and the next
// waypoint; hover when the obstacle is very close), Algorithm 4 (the
// proportional roll and vertical-speed commands), Eq. 13-14 (the safety
// margins) and Eq. 15-16 (the same maneuver as velocity commands), plus the
// backward maneuver of the second scenario (section 5.2).
//
// One call is one pass of Algorithm 3's loop body for one detector result:
// decide_avoidance() is pure and stateless, so while an obstacle is seen the
// vehicle keeps moving sideways / vertically at the commanded rate, and
// when it is no longer seen the caller plans the return to the path
// (MissionPath::insert_return_to_path).
//
// Readings of the paper's text and departures (all in docs/avoidance.md):
// - -DeltaY = y_d - w/2 + 20 cm and -DeltaH = z_d - h/2 + 20 cm are sign
//   typos: the margin is subtracted whole, -DeltaY = y_d - (w/2 + 20 cm),
//   as Eq. 13-14 define it (otherwise "down" would climb by 13.5 cm).
// - Eq. 15-16 read V = kappa * ((y_d +/- Safety) - y_d): a proportional law
//   towards the offset target, not kappa times an absolute position.
// - "theta <- 1" is a normalised forward command (AvoidanceConfig::forward_command).
// - psi <- 0 is "no heading change": yaw rate 0.
// - Hover: Algorithm 3 line 6 as written by default (HoverRule).
// - Zones "= 0" and "equal" with pixel tolerances; a side whose zone is 0 is
//   never chosen; no free zone on either axis hovers (each a config field).
// - The vehicle's heading generalises the paper's "flies along its x-axis":
//   left/right are the camera's, so y is measured to the right of the heading.
//
// Frames: positions in local NED (hal/autopilot.hpp): x north, y east,
// z down. The paper's z grows upwards, so its "z_w > z_d: go up" is
// z_w < z_d here, and a climb is a negative NED vz.
#pragma once
#include <cstdint>

#include "algo/avoidance/avoidance_config.hpp"
#include "algo/expansion/expansion_result.hpp"
#include "algo/avoidance/mission_path.hpp"

namespace loom {

// The mission's own mode: flying its path (first scenario) or holding a
// hover (second scenario).
enum class MissionMode : std::uint8_t { kFollowPath, kHoldHover };
const char* to_string(MissionMode mode);

enum class AvoidanceAction : std::uint8_t {
  kContinueMission,  // no obstacle: the mission's own commands apply (nav is zero, do not send it)
  kAvoid,            // Algorithm 3 lines 7-29: maneuver while going on forward
  kHover,            // Algorithm 3 line 31: Nav(0, 0, 0, 0), the obstacle is very close
  kHoverNoFreeZone,  // departure: nothing free on either axis (AvoidanceConfig::hover_without_free_zone)
  kBackward,         // section 5.2: hovering and an obstacle approaches, fly away from it
};
const char* to_string(AvoidanceAction action);

// Mr_rl and Mr_ud of Algorithm 3, as the side they select.
enum class LateralManeuver : std::uint8_t { kNone, kLeft, kRight };
enum class VerticalManeuver : std::uint8_t { kNone, kUp, kDown };
const char* to_string(LateralManeuver maneuver);
const char* to_string(VerticalManeuver maneuver);

struct AvoidanceInput {
  bool obstacle = false;  // Algorithm 1's Obs (ExpansionResult::obstacle)
  FreeZones zones;        // tau = (tau_l, tau_r, tau_u, tau_d), ROI pixels (Eq. 8-9)
  // Algorithm 3 line 6: ObAreaRatio = ratio(C) (Eq. 6), KPSizeRatio =
  // ratio(mkp) (Eq. 5), and the limits they are compared with (the paper's
  // 2 and 1.5; the detector scales them with its interval, see docs/avoidance.md).
  double ratio_c = 0.0;
  double ratio_mkp = 0.0;
  double hover_area_ratio = 2.0;
  double hover_size_ratio = 1.5;
  NedPoint position;       // X = (x_d, y_d, z_d)
  NedPoint next_waypoint;  // WP = (x_w, y_w, z_w), Algorithm 3 line 7
  float heading_rad = 0.0f;  // the vehicle's yaw (the camera looks along it); 0 = the paper's x-axis
  MissionMode mode = MissionMode::kFollowPath;
};

// Nav(phi, theta, psi, vartheta): the paper's command, the AR.Drone's inputs.
struct NavCommand {
  float roll_rad = 0.0f;         // phi: positive rolls right (moves the vehicle to its right)
  float forward_command = 0.0f;  // theta, normalised: +1 forward at cruise, -1 backward, 0 none
  float yaw_rad = 0.0f;          // psi: heading change, always 0 (hold the heading)
  float climb_rate_mps = 0.0f;   // vartheta: vertical speed, up positive
};

// The same command as the attitude setpoint of hal::AttitudeSetpoint (field
// for field; algo/ does not include hal/): NED body angles, nose-down pitch
// negative (flying forward), climb up positive.
struct AttitudeCommand {
  float roll_rad = 0.0f;
  float pitch_rad = 0.0f;
  float yaw_rate_radps = 0.0f;
  float climb_rate_mps = 0.0f;
};

// The velocity form (Eq. 15-16), as hal::VelocitySetpoint: NED, z down.
struct VelocityCommand {
  NedVelocity velocity;
  float yaw_rate_radps = 0.0f;
};

struct AvoidanceDecision {
  AvoidanceAction action = AvoidanceAction::kContinueMission;
  LateralManeuver lateral = LateralManeuver::kNone;    // Mr_rl
  VerticalManeuver vertical = VerticalManeuver::kNone;  // Mr_ud
  float safety_lr_m = 0.0f;  // Eq. 13
  float safety_ud_m = 0.0f;  // Eq. 14
  // "The new waypoint out of the path": X moved by +/-Safety_lr to the
  // chosen side and +/-Safety_ud up or down (= the position when no maneuver).
  NedPoint target;
  NavCommand nav;
  AttitudeCommand attitude;
  VelocityCommand velocity;
};

// Eq. 13-14.
float safety_lr_m(const AvoidanceConfig& config);
float safety_ud_m(const AvoidanceConfig& config);

// Algorithm 3 line 6 negated (per HoverRule): the obstacle is very close.
bool hover_condition(double ratio_c, double ratio_mkp, double hover_area_ratio, double hover_size_ratio,
                     HoverRule rule);

// Algorithm 3 lines 8-16: `waypoint_right_m` is y_w - y_d measured to the
// right of the heading (> 0: the waypoint is to the right).
LateralManeuver choose_lateral(const FreeZones& zones, float waypoint_right_m, const AvoidanceConfig& config);
// Algorithm 3 lines 18-26: `waypoint_up_m` is the waypoint's height above
// the vehicle (the paper's z_w - z_d; -(z_w - z_d) in NED).
VerticalManeuver choose_vertical(const FreeZones& zones, float waypoint_up_m, const AvoidanceConfig& config);

// Algorithm 4: phi and vartheta for the chosen maneuvers, with the limits.
float roll_command_rad(LateralManeuver maneuver, const AvoidanceConfig& config);
float climb_command_mps(VerticalManeuver maneuver, const AvoidanceConfig& config);

// Algorithms 3-4, Eq. 13-16 and the backward maneuver: one decision.
AvoidanceDecision decide_avoidance(const AvoidanceInput& input, const AvoidanceConfig& config);

}  // namespace loom
