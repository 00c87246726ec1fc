// Closed-loop flights: the firmware app flies scenarios
// in the simulation (host_sim/flight/flight) and
//  - passes a textured person-sized panel in its path left or right;
//  - passes a wide hanging obstacle over or under it;
//  - backs away from a walker while it hovers;
//  - does not detect an untextured wall (the paper's Fig. 15 limit) and,
//    flying on blind, hits it (documented in docs/avoidance.md);
//  - flies the same trajectory twice for the same scenario and seed.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <cmath>
#include <string>

#include "host_sim/flight/flight.hpp"
#include "host_sim/flight/scenario.hpp"
#include "tests/support/emulation.hpp"

using loom::host::FlightEnd;
using loom::host::FlightOptions;
using loom::host::FlightResult;
using loom::host::Scenario;

namespace {

std::string scenario_dir() { return std::string(LOOM_SOURCE_DIR) + "/host_sim/scenarios"; }

FlightOptions test_options() {
  FlightOptions o;
  const std::string textures = std::string(LOOM_DATA_DIR) + "/textures";
  struct stat st {};
  if (::stat(textures.c_str(), &st) == 0) {
    o.textures_dir = textures;
  } else {
    MESSAGE("textures not found at " << textures << ": procedural textures");
  }
  return o;
}

FlightResult fly_text(const std::string& text, std::uint32_t seed) {
  Scenario scenario;
  std::string error;
  REQUIRE_MESSAGE(loom::host::parse_scenario(text, seed, &scenario, &error), error);
  FlightResult result;
  REQUIRE_MESSAGE(loom::host::fly_scenario(scenario, test_options(), &result, &error), error);
  return result;
}

FlightResult fly_file(const char* name, std::uint32_t seed, Scenario* scenario_out = nullptr) {
  Scenario scenario;
  std::string error;
  REQUIRE_MESSAGE(loom::host::load_scenario_file(scenario_dir() + "/" + name, seed, &scenario, &error), error);
  FlightResult result;
  REQUIRE_MESSAGE(loom::host::fly_scenario(scenario, test_options(), &result, &error), error);
  if (scenario_out != nullptr) *scenario_out = scenario;
  return result;
}

// Where the trajectory is while its x is inside [x0, x1] (the obstacle's depth).
struct Passage {
  double min_abs_y = 1e9, max_abs_y = 0, min_alt = 1e9, max_alt = 0;
  int samples = 0;
};
Passage passage(const FlightResult& r, double x0, double x1) {
  Passage p;
  for (const auto& s : r.samples) {
    if (s.position_ned_m[0] < x0 || s.position_ned_m[0] > x1) continue;
    ++p.samples;
    p.min_abs_y = std::min(p.min_abs_y, std::fabs(s.position_ned_m[1]));
    p.max_abs_y = std::max(p.max_abs_y, std::fabs(s.position_ned_m[1]));
    p.min_alt = std::min(p.min_alt, -s.position_ned_m[2]);
    p.max_alt = std::max(p.max_alt, -s.position_ned_m[2]);
  }
  return p;
}

}  // namespace

TEST_CASE("a textured person-sized panel in the path is detected and passed left or right, then the goal is reached") {
  if (loom::test::under_emulation()) {
    // Under qemu a flight takes minutes; the aarch64 detector's agreement is
    // checked by the other integration tests, the flight by host builds.
    MESSAGE("under emulation: the closed-loop flight runs in the host builds only");
    return;
  }
  const int seeds = loom::test::reduced_data_run() ? 1 : 3;
  for (int seed = 1; seed <= seeds; ++seed) {
    Scenario scenario;
    const FlightResult r = fly_file("straight_panel.scn", std::uint32_t(seed), &scenario);
    CAPTURE(seed);
    CHECK(r.end == FlightEnd::kGoalReached);
    REQUIRE(!r.obstacles.empty());
    CHECK(r.obstacles[0].detected);
    CHECK(!r.obstacles[0].hit);
    const auto& panel = scenario.world.objects[0];
    // Abeam the panel (its depth plus the body's half length) every sample
    // has the body clear of it: wholly left of its left edge, wholly right
    // of its right edge, or above its top.
    const double half_w = 0.584 / 2.0, half_h = 0.065, half_l = 0.544 / 2.0;
    const double left_edge = panel.y_m - panel.size_m.y / 2.0, right_edge = panel.y_m + panel.size_m.y / 2.0;
    int abeam = 0, clear = 0;
    for (const auto& sample : r.samples) {
      const double x = sample.position_ned_m[0], y = sample.position_ned_m[1], alt = -sample.position_ned_m[2];
      if (std::fabs(x - panel.x_m) > panel.size_m.x / 2.0 + half_l) continue;
      ++abeam;
      if (y + half_w < left_edge || y - half_w > right_edge || alt - half_h > panel.size_m.z) ++clear;
    }
    CHECK(abeam > 0);
    CHECK(clear == abeam);
    CHECK(r.nav_counters.episodes >= 1);
  }
}

TEST_CASE("a wide hanging obstacle is passed over or under it") {
  if (loom::test::reduced_data_run()) {
    MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): the hanging-obstacle flight runs in the host release build only");
    return;
  }
  // 5 m wide: no free zone left or right in the ROI at detection range, so
  // Algorithm 3 can only choose up or down.
  const std::string text =
      "scenario straight\nname hanging_wide\nenvironment indoor\nsensor noise_sigma=2\n"
      "room min_x=-5 max_x=30 half_width=6 ceiling=3.6\nstart x=0 y=0 altitude=1.5\n"
      "waypoint x=18 y=0 altitude=1.5\ntimeout_s 40\n"
      "obstacle class=hanging shape=box x=9 y=0 bottom=1.25 length=0.4 width=5 height=0.7 texture=leuvenA\n";
  const FlightResult r = fly_text(text, 1);
  CHECK(r.end == FlightEnd::kGoalReached);
  REQUIRE(!r.obstacles.empty());
  CHECK(r.obstacles[0].detected);
  CHECK(!r.obstacles[0].hit);
  const Passage p = passage(r, 8.8, 9.2);
  REQUIRE(p.samples > 0);
  // Under it: the body's top below 1.25 m; over it: the body's bottom above 1.95 m.
  const double half_h = 0.065;
  CHECK((p.max_alt + half_h < 1.25 || p.min_alt - half_h > 1.95));
}

TEST_CASE("hovering, the vehicle backs away from a walker coming at it (the second scenario)") {
  if (loom::test::reduced_data_run()) {
    MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): the hover flight runs in the host release build only");
    return;
  }
  const FlightResult r = fly_file("hover_backward.scn", 1);
  CHECK(r.end == FlightEnd::kHoverHeld);
  CHECK(r.nav_counters.backward_maneuvers >= 1);
  REQUIRE(!r.obstacles.empty());
  CHECK(r.obstacles[0].detected);
  CHECK(!r.obstacles[0].hit);
}

TEST_CASE("an untextured wall gives no keypoints to grow and is not detected; flying on blind the vehicle hits it") {
  if (loom::test::reduced_data_run()) {
    MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): the untextured wall flight runs in the host release build only");
    return;
  }
  const FlightResult r = fly_file("untextured_wall.scn", 1);
  REQUIRE(!r.obstacles.empty());
  CHECK(!r.obstacles[0].detected);  // the paper's known limit (Fig. 15: ratios 1 and 1)
  CHECK(r.end == FlightEnd::kCollision);
  CHECK(r.obstacles[0].hit);
}

TEST_CASE("a flight is deterministic: the same scenario and seed fly the same trajectory") {
  if (loom::test::reduced_data_run()) {
    MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): determinism is checked in the host release build");
    return;
  }
  const FlightResult a = fly_file("straight_panel.scn", 7);
  const FlightResult b = fly_file("straight_panel.scn", 7);
  REQUIRE(a.samples.size() == b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    for (int k = 0; k < 3; ++k) REQUIRE(a.samples[i].position_ned_m[k] == b.samples[i].position_ned_m[k]);
  CHECK(a.events == b.events);
}
