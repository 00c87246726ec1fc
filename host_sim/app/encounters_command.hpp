// `loom_sim encounters --n N --seed S --out OUT [--truth-tracks] [--jobs J] [--data DIR]`:
// closed-loop encounters with moving intruders (host_sim/flight/encounter.hpp)
// through rendered frames and the firmware app, each flown under the four
// policies of the decision (algo/planning/decision.hpp): straight, reactive
// only, free zone only, full. Prints success per geometry and policy,
// separation, path overhead, replanning, planning time and tree use; writes
// OUT/encounters.csv and the top/side plots of the first encounter.
// docs/closed-loop.md, "Encounters", explains how to read it.
#pragma once
#include <string>
#include <vector>

#include "algo/planning/decision.hpp"
#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/shard_merge.hpp"
#include "host_sim/flight/encounter.hpp"
#include "host_sim/flight/flight.hpp"

namespace loom::host {

// The flight options of one policy (the encounter's intruders, the planner
// and navigator limits of the truth vehicle, the policy).
FlightOptions encounter_flight_options(const Encounter& e, DecisionPolicy policy, bool truth_tracks,
                                       const std::string& textures_dir);
int run_encounters_command(const CliArgs& args, const char* default_data_dir);
// `loom_sim merge` of encounters shards (`--shard K/N`, docs/closed-loop.md,
// "Sharding and merging"): encounters.csv merged, the plots and event logs
// copied, the report printed from the shards' totals added up. 0, or 1
// with the reason said when a file cannot be merged.
int merge_encounter_shards(const std::vector<ShardFolder>& shards, const std::string& out_dir);

}  // namespace loom::host
