// Seed 000, section 4: Algorithms 3-4, Eq. 13-16, and the backward maneuver
// of section 5.2. See avoidance.hpp for the readings of the text.
#include "algo/avoidance/avoidance.hpp"

#include <cmath>

namespace loom {

namespace {

float clamp_abs(float value, float limit) { return std::fmin(std::fmax(value, -limit), limit); }

// The shape both axes of Algorithm 3 share (lines 8-16 and 18-26).
enum class ZoneChoice : std::uint8_t { kNone, kFirst, kSecond };

ZoneChoice choose_zone(float first_px, float second_px, bool second_on_tie, const AvoidanceConfig& config) {
  // "> zero" rather than "<= zero" so that a NaN zone counts as no room.
  const bool first_free = first_px > config.zero_zone_px;
  const bool second_free = second_px > config.zero_zone_px;
  if (!first_free && !second_free) return ZoneChoice::kNone;  // line 8 / 18
  // One side blocked: the other is the wider one (line 16 / 26). Checked
  // before the tie so that the tolerance never sends the vehicle into a
  // zone of zero width; with zero tolerances this is the paper's order.
  if (!first_free) return ZoneChoice::kSecond;
  if (!second_free) return ZoneChoice::kFirst;
  if (std::fabs(first_px - second_px) <= config.equal_zones_tolerance_px)  // line 10 / 20
    return second_on_tie ? ZoneChoice::kSecond : ZoneChoice::kFirst;
  return first_px > second_px ? ZoneChoice::kFirst : ZoneChoice::kSecond;  // line 16 / 26: max
}

// +1 right / up, -1 left / down, 0 none: the side of +/-DeltaY, +/-DeltaH.
float side(LateralManeuver m) {
  return m == LateralManeuver::kRight ? 1.0f : (m == LateralManeuver::kLeft ? -1.0f : 0.0f);
}
float side(VerticalManeuver m) {
  return m == VerticalManeuver::kUp ? 1.0f : (m == VerticalManeuver::kDown ? -1.0f : 0.0f);
}

// The attitude and velocity forms of one Nav(). `right_mps` and `up_mps`
// are Eq. 15-16's V_lr and V_ud (already limited), in the heading's frame.
void fill_setpoints(const NavCommand& nav, float right_mps, float up_mps, float heading_rad,
                    const AvoidanceConfig& config, AvoidanceDecision* d) {
  d->nav = nav;
  d->attitude.roll_rad = nav.roll_rad;
  // Forward is nose down: a negative NED pitch.
  d->attitude.pitch_rad = -clamp_abs(nav.forward_command * config.forward_pitch_rad, config.max_pitch_rad);
  d->attitude.yaw_rate_radps = 0.0f;  // psi <- 0: hold the heading
  d->attitude.climb_rate_mps = nav.climb_rate_mps;

  const float c = std::cos(heading_rad), s = std::sin(heading_rad);
  const float forward_mps = nav.forward_command * config.forward_speed_mps;
  d->velocity.velocity.vx_mps = c * forward_mps - s * right_mps;
  d->velocity.velocity.vy_mps = s * forward_mps + c * right_mps;
  d->velocity.velocity.vz_mps = -up_mps;  // NED: up is -z
  d->velocity.yaw_rate_radps = 0.0f;
}

}  // namespace

const char* to_string(HoverRule rule) {
  switch (rule) {
    case HoverRule::kEitherRatio: return "either_ratio";
    case HoverRule::kBothRatios: return "both_ratios";
  }
  return "?";
}

const char* to_string(MissionMode mode) {
  switch (mode) {
    case MissionMode::kFollowPath: return "follow_path";
    case MissionMode::kHoldHover: return "hold_hover";
  }
  return "?";
}

const char* to_string(AvoidanceAction action) {
  switch (action) {
    case AvoidanceAction::kContinueMission: return "continue";
    case AvoidanceAction::kAvoid: return "avoid";
    case AvoidanceAction::kHover: return "hover";
    case AvoidanceAction::kHoverNoFreeZone: return "hover_no_free_zone";
    case AvoidanceAction::kBackward: return "backward";
  }
  return "?";
}

const char* to_string(LateralManeuver maneuver) {
  switch (maneuver) {
    case LateralManeuver::kNone: return "none";
    case LateralManeuver::kLeft: return "left";
    case LateralManeuver::kRight: return "right";
  }
  return "?";
}

const char* to_string(VerticalManeuver maneuver) {
  switch (maneuver) {
    case VerticalManeuver::kNone: return "none";
    case VerticalManeuver::kUp: return "up";
    case VerticalManeuver::kDown: return "down";
  }
  return "?";
}

float safety_lr_m(const AvoidanceConfig& config) { return config.vehicle_width_m / 2.0f + config.safety_clearance_m; }
float safety_ud_m(const AvoidanceConfig& config) { return config.vehicle_height_m / 2.0f + config.safety_clearance_m; }

bool hover_condition(double ratio_c, double ratio_mkp, double hover_area_ratio, double hover_size_ratio,
                     HoverRule rule) {
  if (rule == HoverRule::kBothRatios) return ratio_c > hover_area_ratio && ratio_mkp > hover_size_ratio;
  // Line 6 as written: avoid only while both are within their limits.
  return !(ratio_c <= hover_area_ratio && ratio_mkp <= hover_size_ratio);
}

LateralManeuver choose_lateral(const FreeZones& zones, float waypoint_right_m, const AvoidanceConfig& config) {
  // Line 11: y_w > y_d goes right, anything else (level included) left.
  switch (choose_zone(zones.left_px, zones.right_px, waypoint_right_m > 0.0f, config)) {
    case ZoneChoice::kFirst: return LateralManeuver::kLeft;
    case ZoneChoice::kSecond: return LateralManeuver::kRight;
    case ZoneChoice::kNone: break;
  }
  return LateralManeuver::kNone;
}

VerticalManeuver choose_vertical(const FreeZones& zones, float waypoint_up_m, const AvoidanceConfig& config) {
  // Line 21: z_w > z_d (the paper's z is up) goes up, anything else down.
  switch (choose_zone(zones.down_px, zones.up_px, waypoint_up_m > 0.0f, config)) {
    case ZoneChoice::kFirst: return VerticalManeuver::kDown;
    case ZoneChoice::kSecond: return VerticalManeuver::kUp;
    case ZoneChoice::kNone: break;
  }
  return VerticalManeuver::kNone;
}

// Algorithm 4 lines 2-7: phi = K_phi * (+/-DeltaY - y_d) with
// +/-DeltaY = y_d +/- Safety_lr, that is +/-K_phi * Safety_lr (computed so,
// without the cancellation of subtracting two large coordinates).
float roll_command_rad(LateralManeuver maneuver, const AvoidanceConfig& config) {
  return clamp_abs(side(maneuver) * config.roll_gain_rad_per_m * safety_lr_m(config), config.max_roll_rad);
}

// Algorithm 4 lines 8-13: vartheta = K_h * (+/-DeltaH - z_d) = +/-K_h * Safety_ud, up positive.
float climb_command_mps(VerticalManeuver maneuver, const AvoidanceConfig& config) {
  return clamp_abs(side(maneuver) * config.climb_gain_per_s * safety_ud_m(config), config.max_climb_rate_mps);
}

AvoidanceDecision decide_avoidance(const AvoidanceInput& in, const AvoidanceConfig& config) {
  AvoidanceDecision d;
  d.safety_lr_m = safety_lr_m(config);
  d.safety_ud_m = safety_ud_m(config);
  d.target = in.position;
  if (!in.obstacle) return d;  // Algorithm 3 runs only on Obs (Algorithm 1 line 15)

  if (in.mode == MissionMode::kHoldHover) {
    // Section 5.2: hovering, an obstacle approaches: fly away from it along
    // the optical axis. Checked before the hover rule: Nav(0, 0, 0, 0) is
    // what the vehicle is already doing while the obstacle closes in.
    d.action = AvoidanceAction::kBackward;
    NavCommand nav;
    nav.forward_command = -config.backward_command;
    fill_setpoints(nav, 0.0f, 0.0f, in.heading_rad, config, &d);
    return d;
  }

  if (hover_condition(in.ratio_c, in.ratio_mkp, in.hover_area_ratio, in.hover_size_ratio, config.hover_rule)) {
    d.action = AvoidanceAction::kHover;  // line 31: Nav(0, 0, 0, 0), every setpoint zero
    return d;
  }

  // Line 7, WP <- Read(): the waypoint's side in the heading's frame.
  const float c = std::cos(in.heading_rad), s = std::sin(in.heading_rad);
  const float dx = in.next_waypoint.x_m - in.position.x_m;
  const float dy = in.next_waypoint.y_m - in.position.y_m;
  const float waypoint_right_m = -s * dx + c * dy;
  const float waypoint_up_m = -(in.next_waypoint.z_m - in.position.z_m);

  d.lateral = choose_lateral(in.zones, waypoint_right_m, config);
  d.vertical = choose_vertical(in.zones, waypoint_up_m, config);
  if (d.lateral == LateralManeuver::kNone && d.vertical == VerticalManeuver::kNone &&
      config.hover_without_free_zone) {
    d.action = AvoidanceAction::kHoverNoFreeZone;
    return d;
  }
  d.action = AvoidanceAction::kAvoid;

  // Line 2: +/-DeltaY = y_d +/- Safety_lr, +/-DeltaH = z_d +/- Safety_ud
  // (the paper's z up; NED z down), as a point in NED.
  const float right_m = side(d.lateral) * d.safety_lr_m;
  const float up_m = side(d.vertical) * d.safety_ud_m;
  d.target = NedPoint{in.position.x_m - s * right_m, in.position.y_m + c * right_m, in.position.z_m - up_m};

  // Lines 17, 27, 28: Nav(phi, theta <- 1, psi <- 0, vartheta).
  NavCommand nav;
  nav.roll_rad = roll_command_rad(d.lateral, config);
  nav.forward_command = config.forward_command;
  nav.climb_rate_mps = climb_command_mps(d.vertical, config);
  // Eq. 15-16: V = kappa * (target - position) on each axis.
  const float right_mps = clamp_abs(config.kappa_per_s * right_m, config.max_lateral_speed_mps);
  const float up_mps = clamp_abs(config.kappa_per_s * up_m, config.max_climb_rate_mps);
  fill_setpoints(nav, right_mps, up_mps, in.heading_rad, config, &d);
  return d;
}

}  // namespace loom
