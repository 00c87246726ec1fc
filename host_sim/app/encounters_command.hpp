// `loom_sim encounters --n N --seed S --out OUT [--truth-tracks] [--jobs J] [--data DIR]`:
// closed-loop encounters with moving intruders (host_sim/flight/encounter.hpp)
// through rendered frames and the firmware app, each flown under the four
// policies of the decision (algo/planning/decision.hpp): straight, reactive
// only, free zone only, full. Prints success per geometry and policy,
// separation, path overhead, replanning, planning time and tree use; writes
// OUT/encounters.csv and the top/side plots of the first encounter.
// docs/closed-loop.md, "Encounters", explains how to read it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "algo/planning/decision.hpp"
#include "host_sim/app/cli_args.hpp"
#include "host_sim/flight/encounter.hpp"
#include "host_sim/flight/flight.hpp"

namespace loom::host {

inline constexpr int kEncounterPolicyCount = 4;
inline constexpr DecisionPolicy kEncounterPolicies[kEncounterPolicyCount] = {
    DecisionPolicy::kStraight, DecisionPolicy::kReactiveOnly, DecisionPolicy::kFreeZoneOnly, DecisionPolicy::kFull};

// One policy's flight of one encounter, reduced to what the report needs.
struct EncounterRun {
  bool ok = false;  // flown (false: start-up refused, see error)
  std::string error;
  bool success = false;  // goal reached in time, no collision, the safety zone kept
  FlightEnd end = FlightEnd::kTimeout;
  bool safety_violated = false;
  double min_separation_m = 0.0;
  double path_overhead = 0.0;  // flown length / straight mission length - 1
  int plans = 0, replans = 0, commits = 0, reactive_actions = 0;
  int max_tree_nodes_used = 0, tree_node_capacity = 0;
  std::uint32_t plan_overruns = 0;
  std::vector<double> plan_times_ms;
  std::vector<FlightSample> samples;  // kept for the plotted encounter only
};

struct EncounterRecord {
  Encounter encounter;
  EncounterRun runs[kEncounterPolicyCount];
};

// The flight options of one policy (the encounter's intruders, the planner
// and navigator limits of the truth vehicle, the policy).
FlightOptions encounter_flight_options(const Encounter& e, DecisionPolicy policy, bool truth_tracks,
                                       const std::string& textures_dir);
// Flies encounter `index` of (spec, seed) under every policy.
EncounterRecord fly_encounter(const EncounterSpec& spec, std::uint32_t seed, int index, bool truth_tracks,
                              const std::string& textures_dir, bool keep_samples);

int run_encounters_command(const CliArgs& args, const char* default_data_dir);

}  // namespace loom::host
