// Seed 000, section 4: Algorithm 3 (maneuver choice, hover), Algorithm 4
// (proportional commands), Eq. 13-16, and the backward maneuver of the
// second scenario (section 5.2). Frames: NED, y right of the heading, z down.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>

#include "algo/avoidance/avoidance.hpp"

using namespace loom;

namespace {

// Expected maneuver for a waypoint on the positive side (right / above),
// the negative side (left / below) and level with the vehicle.
enum class Side : int { kNone, kNegative, kPositive };

struct ZoneCase {
  const char* name;
  float negative_px;  // tau_l (lateral) or tau_d (vertical)
  float positive_px;  // tau_r (lateral) or tau_u (vertical)
  Side when_waypoint_positive, when_waypoint_negative, when_waypoint_level;
};

// One axis of Algorithm 3 (lines 8-16, or 18-26 with down/up for left/right).
// Default tolerances: a zone <= 0.5 px is zero, zones within 2 px are equal.
constexpr ZoneCase kZoneCases[] = {
    {"both zones zero", 0.0f, 0.0f, Side::kNone, Side::kNone, Side::kNone},
    {"both zones below a pixel", 0.4f, 0.3f, Side::kNone, Side::kNone, Side::kNone},
    {"negative zone zero", 0.0f, 120.0f, Side::kPositive, Side::kPositive, Side::kPositive},
    {"positive zone zero", 120.0f, 0.0f, Side::kNegative, Side::kNegative, Side::kNegative},
    {"equal zones", 100.0f, 100.0f, Side::kPositive, Side::kNegative, Side::kNegative},
    {"equal within the tolerance", 100.0f, 101.5f, Side::kPositive, Side::kNegative, Side::kNegative},
    {"positive wider just beyond the tolerance", 100.0f, 102.5f, Side::kPositive, Side::kPositive, Side::kPositive},
    {"negative wider", 150.0f, 80.0f, Side::kNegative, Side::kNegative, Side::kNegative},
    {"positive wider", 80.0f, 150.0f, Side::kPositive, Side::kPositive, Side::kPositive},
};

// Waypoint offsets (metres) putting it on each side; the index is Side's order after kNone.
struct WaypointSide {
  const char* name;
  float offset_m;  // to the right (lateral) or upwards (vertical)
  int expect_index;  // 0: positive, 1: negative, 2: level
};
constexpr WaypointSide kWaypointSides[] = {
    {"waypoint on the positive side", 2.0f, 0},
    {"waypoint on the negative side", -2.0f, 1},
    {"waypoint level", 0.0f, 2},
};

Side expected(const ZoneCase& c, int index) {
  return index == 0 ? c.when_waypoint_positive : (index == 1 ? c.when_waypoint_negative : c.when_waypoint_level);
}

LateralManeuver as_lateral(Side s) {
  return s == Side::kPositive ? LateralManeuver::kRight
                              : (s == Side::kNegative ? LateralManeuver::kLeft : LateralManeuver::kNone);
}
VerticalManeuver as_vertical(Side s) {
  return s == Side::kPositive ? VerticalManeuver::kUp
                              : (s == Side::kNegative ? VerticalManeuver::kDown : VerticalManeuver::kNone);
}
float sign_of(Side s) { return s == Side::kPositive ? 1.0f : (s == Side::kNegative ? -1.0f : 0.0f); }

const NedPoint kPosition{12.0f, -3.0f, -1.5f};
constexpr float kHalfPi = 1.5707963f;

// An obstacle in the path, not yet very close (ratios inside the hover limits).
AvoidanceInput approaching(const FreeZones& zones, float waypoint_right_m, float waypoint_up_m) {
  AvoidanceInput in;
  in.obstacle = true;
  in.zones = zones;
  in.ratio_c = 1.8;
  in.ratio_mkp = 1.3;
  in.position = kPosition;
  // Heading 0 (north): right is +y (east), up is -z.
  in.next_waypoint = NedPoint{kPosition.x_m + 5.0f, kPosition.y_m + waypoint_right_m, kPosition.z_m - waypoint_up_m};
  return in;
}

FreeZones zones_of(const ZoneCase& lateral, const ZoneCase& vertical) {
  FreeZones z;
  z.left_px = lateral.negative_px;
  z.right_px = lateral.positive_px;
  z.down_px = vertical.negative_px;
  z.up_px = vertical.positive_px;
  return z;
}

}  // namespace

TEST_CASE("the safety margins are half the vehicle plus 20 cm (Eq. 13-14), with the paper's drone by default") {
  const AvoidanceConfig c;
  CHECK(safety_lr_m(c) == doctest::Approx(0.584 / 2 + 0.20));
  CHECK(safety_ud_m(c) == doctest::Approx(0.13 / 2 + 0.20));
  AvoidanceConfig big = c;
  big.vehicle_width_m = 1.0f;
  big.vehicle_height_m = 0.4f;
  CHECK(safety_lr_m(big) == doctest::Approx(0.70));
  CHECK(safety_ud_m(big) == doctest::Approx(0.40));
}

// Every combination of free zones on both axes and of the waypoint's side on
// both axes (9 x 3 x 9 x 3 cases), in the manner of PX4's position-control test.
TEST_CASE("Algorithm 3 chooses each axis from its zones and the waypoint, independently, and Algorithm 4 commands it") {
  const AvoidanceConfig config;
  const float s_lr = safety_lr_m(config);
  const float s_ud = safety_ud_m(config);
  int combinations = 0;
  for (const ZoneCase& lat : kZoneCases) {
    for (const WaypointSide& wy : kWaypointSides) {
      for (const ZoneCase& ver : kZoneCases) {
        for (const WaypointSide& wz : kWaypointSides) {
          CAPTURE(lat.name);
          CAPTURE(wy.name);
          CAPTURE(ver.name);
          CAPTURE(wz.name);
          ++combinations;
          // GIVEN: an obstacle in the path with these free zones, the next
          // waypoint on these sides, ratios below the hover limits.
          const AvoidanceInput in = approaching(zones_of(lat, ver), wy.offset_m, wz.offset_m);
          // WHEN: Algorithm 3 runs.
          const AvoidanceDecision d = decide_avoidance(in, config);
          // THEN: each axis takes the side the table says,
          const Side want_lat = expected(lat, wy.expect_index);
          const Side want_ver = expected(ver, wz.expect_index);
          CHECK(d.lateral == as_lateral(want_lat));
          CHECK(d.vertical == as_vertical(want_ver));
          // with no free zone on either axis a hover (the default departure),
          if (want_lat == Side::kNone && want_ver == Side::kNone) {
            CHECK(d.action == AvoidanceAction::kHoverNoFreeZone);
            CHECK(d.nav.roll_rad == 0.0f);
            CHECK(d.nav.forward_command == 0.0f);
            CHECK(d.velocity.velocity.vx_mps == 0.0f);
            continue;
          }
          CHECK(d.action == AvoidanceAction::kAvoid);
          // and the commands of Algorithm 4 / Eq. 15-16 with the margins:
          // roll right positive, climb up positive, NED velocity z down.
          const float lr = sign_of(want_lat), ud = sign_of(want_ver);
          CHECK(d.nav.roll_rad == doctest::Approx(lr * config.roll_gain_rad_per_m * s_lr));
          CHECK(d.nav.climb_rate_mps == doctest::Approx(ud * config.climb_gain_per_s * s_ud));
          CHECK(d.nav.forward_command == 1.0f);  // theta <- 1
          CHECK(d.nav.yaw_rad == 0.0f);          // psi <- 0
          CHECK(d.attitude.roll_rad == d.nav.roll_rad);
          CHECK(d.attitude.pitch_rad == doctest::Approx(-config.forward_pitch_rad));
          CHECK(d.attitude.climb_rate_mps == d.nav.climb_rate_mps);
          CHECK(d.attitude.yaw_rate_radps == 0.0f);
          CHECK(d.velocity.velocity.vx_mps == doctest::Approx(config.forward_speed_mps));
          CHECK(d.velocity.velocity.vy_mps == doctest::Approx(lr * config.kappa_per_s * s_lr));
          CHECK(d.velocity.velocity.vz_mps == doctest::Approx(-ud * config.kappa_per_s * s_ud));
          // The offset target, +/-DeltaY and +/-DeltaH as a NED point.
          CHECK(d.target.x_m == kPosition.x_m);
          CHECK(d.target.y_m == doctest::Approx(kPosition.y_m + lr * s_lr));
          CHECK(d.target.z_m == doctest::Approx(kPosition.z_m - ud * s_ud));
        }
      }
    }
  }
  CHECK(combinations == 9 * 3 * 9 * 3);
}

TEST_CASE("the paper's configuration compares zones exactly and flies on when nothing is free") {
  const AvoidanceConfig paper = AvoidanceConfig::paper();
  FreeZones z;
  z.left_px = 100.0f;
  z.right_px = 101.0f;  // equal by the default tolerance, wider by the paper
  CHECK(choose_lateral(z, -1.0f, AvoidanceConfig{}) == LateralManeuver::kLeft);
  CHECK(choose_lateral(z, -1.0f, paper) == LateralManeuver::kRight);
  z.right_px = 100.0f;
  CHECK(choose_lateral(z, -1.0f, paper) == LateralManeuver::kLeft);
  CHECK(choose_lateral(z, 1.0f, paper) == LateralManeuver::kRight);

  // GIVEN no free zone anywhere, WHEN the paper's algorithm runs, THEN
  // Nav(0, 1, 0, 0): straight on (what hover_without_free_zone prevents).
  const AvoidanceDecision d = decide_avoidance(approaching(FreeZones{}, 1.0f, 1.0f), paper);
  CHECK(d.action == AvoidanceAction::kAvoid);
  CHECK(d.lateral == LateralManeuver::kNone);
  CHECK(d.vertical == VerticalManeuver::kNone);
  CHECK(d.nav.roll_rad == 0.0f);
  CHECK(d.nav.climb_rate_mps == 0.0f);
  CHECK(d.nav.forward_command == 1.0f);
}

TEST_CASE("a zone of zero width is never chosen, however the tolerance is set") {
  AvoidanceConfig loose;
  loose.equal_zones_tolerance_px = 50.0f;
  FreeZones z;
  z.left_px = 0.0f;
  z.right_px = 20.0f;  // "equal" within 50 px, but the left has no room
  CHECK(choose_lateral(z, -3.0f, loose) == LateralManeuver::kRight);
  z.up_px = 0.0f;
  z.down_px = 10.0f;
  CHECK(choose_vertical(z, 3.0f, loose) == VerticalManeuver::kDown);
  z.left_px = std::numeric_limits<float>::quiet_NaN();  // not a number is no room either
  CHECK(choose_lateral(z, -3.0f, loose) == LateralManeuver::kRight);
}

TEST_CASE("going down moves away by the whole margin: the sign typo of -DeltaH and -DeltaY is corrected") {
  const AvoidanceConfig c;
  // Literally -DeltaH - z_d = -h/2 + 20 cm = +0.135 m would climb when going down.
  CHECK(climb_command_mps(VerticalManeuver::kDown, c) == doctest::Approx(-climb_command_mps(VerticalManeuver::kUp, c)));
  CHECK(climb_command_mps(VerticalManeuver::kDown, c) < 0.0f);
  CHECK(roll_command_rad(LateralManeuver::kLeft, c) == doctest::Approx(-roll_command_rad(LateralManeuver::kRight, c)));
  CHECK(roll_command_rad(LateralManeuver::kLeft, c) == doctest::Approx(-c.roll_gain_rad_per_m * safety_lr_m(c)));
  CHECK(roll_command_rad(LateralManeuver::kNone, c) == 0.0f);
  CHECK(climb_command_mps(VerticalManeuver::kNone, c) == 0.0f);
}

TEST_CASE("the commands respect the roll, pitch, climb and lateral-speed limits") {
  AvoidanceConfig c;
  c.roll_gain_rad_per_m = 10.0f;
  c.climb_gain_per_s = 10.0f;
  c.kappa_per_s = 20.0f;
  c.forward_pitch_rad = 1.0f;
  FreeZones z;
  z.right_px = 200.0f;
  z.up_px = 100.0f;
  const AvoidanceDecision d = decide_avoidance(approaching(z, 0.0f, 0.0f), c);
  REQUIRE(d.action == AvoidanceAction::kAvoid);
  CHECK(d.nav.roll_rad == doctest::Approx(c.max_roll_rad));
  CHECK(d.nav.climb_rate_mps == doctest::Approx(c.max_climb_rate_mps));
  CHECK(d.attitude.pitch_rad == doctest::Approx(-c.max_pitch_rad));
  CHECK(d.velocity.velocity.vy_mps == doctest::Approx(c.max_lateral_speed_mps));
  CHECK(d.velocity.velocity.vz_mps == doctest::Approx(-c.max_climb_rate_mps));
}

TEST_CASE("left and right follow the camera when the vehicle does not head north") {
  const AvoidanceConfig c;
  FreeZones z;
  z.right_px = 200.0f;  // go right
  AvoidanceInput in = approaching(z, 0.0f, 0.0f);
  in.heading_rad = kHalfPi;  // heading east: right is south (-x)
  in.next_waypoint = NedPoint{kPosition.x_m, kPosition.y_m + 5.0f, kPosition.z_m};
  const AvoidanceDecision d = decide_avoidance(in, c);
  REQUIRE(d.lateral == LateralManeuver::kRight);
  CHECK(d.target.x_m == doctest::Approx(kPosition.x_m - safety_lr_m(c)));
  CHECK(d.target.y_m == doctest::Approx(kPosition.y_m).epsilon(1e-6));
  CHECK(d.velocity.velocity.vx_mps == doctest::Approx(-c.kappa_per_s * safety_lr_m(c)));
  CHECK(d.velocity.velocity.vy_mps == doctest::Approx(c.forward_speed_mps));  // forward is east
  CHECK(d.nav.roll_rad > 0.0f);  // the roll is the body's: still right

  // Equal zones: a waypoint to the north is on the vehicle's left when it heads east.
  z.left_px = 200.0f;
  in.zones = z;
  in.next_waypoint = NedPoint{kPosition.x_m + 5.0f, kPosition.y_m, kPosition.z_m};
  CHECK(decide_avoidance(in, c).lateral == LateralManeuver::kLeft);
  in.next_waypoint = NedPoint{kPosition.x_m - 5.0f, kPosition.y_m, kPosition.z_m};
  CHECK(decide_avoidance(in, c).lateral == LateralManeuver::kRight);
}

TEST_CASE("hover when the ratios exceed 2.0 and 1.5 (Algorithm 3 line 6, and the text's reading as an option)") {
  struct Case {
    double ratio_c, ratio_mkp;
    bool either, both;
  };
  // GIVEN ObAreaRatio and KPSizeRatio, THEN line 6 as written hovers when
  // either is beyond its limit, the text's reading only when both are.
  const Case cases[] = {
      {1.8, 1.3, false, false}, {2.0, 1.5, false, false},  // at the limits: still avoid (<=)
      {2.01, 1.3, true, false}, {1.8, 1.51, true, false},  {2.5, 1.7, true, true},
      {std::nan(""), 1.3, true, false},
  };
  FreeZones z;
  z.left_px = 100.0f;
  for (const Case& k : cases) {
    CAPTURE(k.ratio_c);
    CAPTURE(k.ratio_mkp);
    CHECK(hover_condition(k.ratio_c, k.ratio_mkp, 2.0, 1.5, HoverRule::kEitherRatio) == k.either);
    CHECK(hover_condition(k.ratio_c, k.ratio_mkp, 2.0, 1.5, HoverRule::kBothRatios) == k.both);
    for (const HoverRule rule : {HoverRule::kEitherRatio, HoverRule::kBothRatios}) {
      AvoidanceConfig c;
      c.hover_rule = rule;
      AvoidanceInput in = approaching(z, 1.0f, 0.0f);
      in.ratio_c = k.ratio_c;
      in.ratio_mkp = k.ratio_mkp;
      const AvoidanceDecision d = decide_avoidance(in, c);
      const bool hover = rule == HoverRule::kEitherRatio ? k.either : k.both;
      CHECK(d.action == (hover ? AvoidanceAction::kHover : AvoidanceAction::kAvoid));
      if (hover) {  // Nav(0, 0, 0, 0) in every form
        CHECK(d.nav.roll_rad == 0.0f);
        CHECK(d.nav.forward_command == 0.0f);
        CHECK(d.nav.climb_rate_mps == 0.0f);
        CHECK(d.attitude.pitch_rad == 0.0f);
        CHECK(d.velocity.velocity.vx_mps == 0.0f);
        CHECK(d.velocity.velocity.vy_mps == 0.0f);
        CHECK(d.velocity.velocity.vz_mps == 0.0f);
      }
    }
  }
}

TEST_CASE("the hover limits are inputs: the detector's interval-scaled limits apply") {
  FreeZones z;
  z.left_px = 100.0f;
  AvoidanceInput in = approaching(z, 1.0f, 0.0f);
  in.ratio_c = 1.5;
  in.ratio_mkp = 1.2;
  CHECK(decide_avoidance(in, AvoidanceConfig{}).action == AvoidanceAction::kAvoid);
  in.hover_area_ratio = 1.4;  // a shorter interval scales the limit down
  CHECK(decide_avoidance(in, AvoidanceConfig{}).action == AvoidanceAction::kHover);
}

TEST_CASE("while the mission hovers, an approaching obstacle sends the vehicle backwards, away from it") {
  const AvoidanceConfig c;
  FreeZones z;
  z.left_px = 30.0f;
  z.right_px = 90.0f;
  for (const double ratio_c : {1.8, 3.0}) {  // close or very close: backward either way
    for (const float heading : {0.0f, 1.0f}) {
      CAPTURE(ratio_c);
      CAPTURE(heading);
      // GIVEN the mission holding a hover, WHEN an obstacle is detected,
      AvoidanceInput in = approaching(z, 1.0f, 0.0f);
      in.mode = MissionMode::kHoldHover;
      in.ratio_c = ratio_c;
      in.heading_rad = heading;
      const AvoidanceDecision d = decide_avoidance(in, c);
      // THEN backward along the optical axis: nose up, velocity opposite the heading.
      CHECK(d.action == AvoidanceAction::kBackward);
      CHECK(d.lateral == LateralManeuver::kNone);
      CHECK(d.vertical == VerticalManeuver::kNone);
      CHECK(d.nav.forward_command == doctest::Approx(-c.backward_command));
      CHECK(d.attitude.pitch_rad == doctest::Approx(c.backward_command * c.forward_pitch_rad));
      CHECK(d.attitude.pitch_rad > 0.0f);
      CHECK(d.nav.roll_rad == 0.0f);
      const float speed = c.backward_command * c.forward_speed_mps;
      CHECK(d.velocity.velocity.vx_mps == doctest::Approx(-speed * std::cos(heading)));
      CHECK(d.velocity.velocity.vy_mps == doctest::Approx(-speed * std::sin(heading)));
      CHECK(d.velocity.velocity.vz_mps == 0.0f);
    }
  }
  // No obstacle while hovering: nothing to do, the hover goes on.
  AvoidanceInput quiet = approaching(z, 1.0f, 0.0f);
  quiet.mode = MissionMode::kHoldHover;
  quiet.obstacle = false;
  CHECK(decide_avoidance(quiet, c).action == AvoidanceAction::kContinueMission);
}

TEST_CASE("without an obstacle the mission continues and the avoidance commands nothing") {
  FreeZones z;
  z.right_px = 100.0f;
  AvoidanceInput in = approaching(z, 1.0f, 1.0f);
  in.obstacle = false;
  in.ratio_c = 5.0;  // ratios alone do not act: Algorithm 3 runs on Obs
  const AvoidanceDecision d = decide_avoidance(in, AvoidanceConfig{});
  CHECK(d.action == AvoidanceAction::kContinueMission);
  CHECK(d.lateral == LateralManeuver::kNone);
  CHECK(d.nav.forward_command == 0.0f);
  CHECK(d.target.y_m == kPosition.y_m);
}

TEST_CASE("the decision is deterministic: the same input gives the same bytes") {
  FreeZones z;
  z.left_px = 77.25f;
  z.right_px = 77.5f;
  z.up_px = 12.0f;
  z.down_px = 40.0f;
  AvoidanceInput in = approaching(z, -0.3f, 0.2f);
  in.heading_rad = 0.7f;
  const AvoidanceDecision a = decide_avoidance(in, AvoidanceConfig{});
  const AvoidanceDecision b = decide_avoidance(in, AvoidanceConfig{});
  CHECK(a.action == AvoidanceAction::kAvoid);
  CHECK(std::memcmp(&a.nav, &b.nav, sizeof a.nav) == 0);
  CHECK(std::memcmp(&a.velocity, &b.velocity, sizeof a.velocity) == 0);
  CHECK(std::memcmp(&a.target, &b.target, sizeof a.target) == 0);
}

TEST_CASE("every enum has a name") {
  CHECK(std::strcmp(to_string(AvoidanceAction::kBackward), "backward") == 0);
  CHECK(std::strcmp(to_string(LateralManeuver::kRight), "right") == 0);
  CHECK(std::strcmp(to_string(VerticalManeuver::kDown), "down") == 0);
  CHECK(std::strcmp(to_string(HoverRule::kBothRatios), "both_ratios") == 0);
  CHECK(std::strcmp(to_string(MissionMode::kHoldHover), "hold_hover") == 0);
}
