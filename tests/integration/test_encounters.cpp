// Encounters with moving intruders in closed loop (host_sim/flight/encounter.hpp,
// host_sim/app/encounters_command.hpp, docs/closed-loop.md "Encounters"):
// the same seed flies the same encounter bit for bit, and on a few
// encounters the full decision keeps the safety zone where straight
// flight does not. Planner obstacles from truth (--truth-tracks).
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <string>

#include "host_sim/app/encounters_command.hpp"
#include "host_sim/flight/encounter.hpp"
#include "host_sim/flight/flight.hpp"
#include "tests/support/emulation.hpp"

namespace {

std::string textures_dir() {
  const std::string textures = std::string(LOOM_DATA_DIR) + "/textures";
  struct stat st {};
  return ::stat(textures.c_str(), &st) == 0 ? textures : std::string();
}

loom::host::FlightResult fly(const loom::host::Encounter& e, loom::DecisionPolicy policy) {
  loom::host::FlightOptions o = loom::host::encounter_flight_options(e, policy, true, textures_dir());
  o.keep_samples = false;
  loom::host::FlightResult r;
  std::string error;
  REQUIRE_MESSAGE(loom::host::fly_scenario(e.scenario, o, &r, &error), error);
  return r;
}

bool success(const loom::host::FlightResult& r) {
  return r.end == loom::host::FlightEnd::kGoalReached && !r.safety_violated;
}

}  // namespace

TEST_CASE("encounters: the same seed draws and flies the same encounter") {
  const loom::host::EncounterSpec spec;
  const loom::host::Encounter a = loom::host::make_encounter(spec, 1, 0);
  const loom::host::Encounter b = loom::host::make_encounter(spec, 1, 0);
  CHECK(a.scenario == b.scenario);
  CHECK(a.intruder_objects == b.intruder_objects);
  const loom::host::Encounter other = loom::host::make_encounter(spec, 2, 0);
  CHECK(other.scenario != a.scenario);
  if (loom::test::reduced_data_run()) {
    MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): the draws only; the flights are checked by the host build");
    return;
  }

  const loom::host::FlightResult r1 = fly(a, loom::DecisionPolicy::kFull);
  const loom::host::FlightResult r2 = fly(b, loom::DecisionPolicy::kFull);
  CHECK(r1.end == r2.end);
  CHECK(r1.frames == r2.frames);
  CHECK(r1.min_separation_m == r2.min_separation_m);
  CHECK(r1.path_length_m == r2.path_length_m);
  CHECK(r1.planner_counters.plans == r2.planner_counters.plans);
  CHECK(r1.planner_counters.commits == r2.planner_counters.commits);
  CHECK(r1.plan_times_ms.size() == r2.plan_times_ms.size());
}

TEST_CASE("encounters: the full decision beats straight flight on head-on and crossing encounters") {
  if (loom::test::reduced_data_run()) {
    MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): skipped, six closed-loop flights; the host build checks them");
    return;
  }
  const loom::host::EncounterSpec spec;
  int full_ok = 0, straight_ok = 0;
  // Seed 1: 0 head-on (three intruders), 2 crossing at 90 deg, 3 crossing at 135 deg with a pillar.
  for (int index : {0, 2, 3}) {
    const loom::host::Encounter e = loom::host::make_encounter(spec, 1, index);
    const loom::host::FlightResult straight = fly(e, loom::DecisionPolicy::kStraight);
    const loom::host::FlightResult full = fly(e, loom::DecisionPolicy::kFull);
    MESSAGE(e.scenario.name << ": straight " << std::string(to_string(straight.end)) << " min separation "
                            << straight.min_separation_m << " m; full " << std::string(to_string(full.end)) << " min separation "
                            << full.min_separation_m << " m, " << full.planner_counters.plans << " plans");
    straight_ok += success(straight) ? 1 : 0;
    full_ok += success(full) ? 1 : 0;
    // Straight flight plans nothing; the full decision's planner ran.
    CHECK(straight.planner_counters.plans == 0);
    CHECK(full.plan_times_ms.size() > 0);
  }
  CHECK(full_ok > straight_ok);
  CHECK(full_ok >= 2);
}
