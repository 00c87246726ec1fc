// fly_scenario refuses a scenario built in code whose timeout or frame rate
// would not fit the flight's integer tick counts (docs/scenario-format.md),
// instead of ending at once with no frame.
#include <doctest/doctest.h>

#include <string>

#include "host_sim/flight/flight.hpp"
#include "host_sim/flight/scenario.hpp"

namespace {

loom::host::Scenario minimal_scenario() {
  loom::host::Scenario s;
  std::string error;
  const bool ok = loom::host::parse_scenario(
      "scenario straight\nname minimal\nstart x=0 y=0 altitude=1.5\nwaypoint x=20 y=0 altitude=1.5\n",
      1, &s, &error);
  INFO(error);
  REQUIRE(ok);
  return s;
}

}  // namespace

TEST_CASE("flight: a timeout or frame rate outside the documented ranges is refused, not flown as zero ticks") {
  loom::host::FlightOptions options;
  options.event_log = nullptr;
  loom::host::FlightResult result;
  std::string error;
  SUBCASE("the control: a valid scenario starts") {
    // Not flown to the end: the check under test comes before the first tick.
    loom::host::Scenario s = minimal_scenario();
    s.max_duration_s = 0.1;
    CHECK(loom::host::fly_scenario(s, options, &result, &error));
    CHECK(result.frames > 0);
  }
  SUBCASE("timeout_s 7.2e7 (the tick count overflowed an int)") {
    loom::host::Scenario s = minimal_scenario();
    s.max_duration_s = 7.2e7;
    CHECK_FALSE(loom::host::fly_scenario(s, options, &result, &error));
    CHECK(error.find("timeout_s") != std::string::npos);
  }
  SUBCASE("fps 1e-300 (the period overflowed int64 us)") {
    loom::host::Scenario s = minimal_scenario();
    s.camera.fps_hz = 1e-300;
    CHECK_FALSE(loom::host::fly_scenario(s, options, &result, &error));
    CHECK(error.find("fps") != std::string::npos);
  }
}
