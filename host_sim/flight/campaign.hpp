// `loom_sim campaign --flights N --seed S --out OUT [--jobs J]`: the
// paper's Tables 1 and 3 in simulation (seed 000, section 5.3-5.4).
//
// Flights are drawn from the seed: three in four are the first scenario
// (a straight path with several obstacles of one environment's classes,
// spaced along it at positions the vehicle does not know), one in four the
// second (hover while obstacles walk towards the vehicle). Environments
// alternate: indoor (steady light; people, obstacle, pillar, wall,
// hanging) and outdoor (changing light; people, obstacle, tree, wall,
// hanging). A share of walls and pillars is untextured (the paper's
// Fig. 15 failure case): they are reported in a class of their own and
// left out of detection_accuracy (they are in the flights, so a flight
// with one counts in avoidance_success like any other).
//
// Each flight's scenario is written as text in the scenario format
// (docs/scenario-format.md) and parsed, so OUT/flights/NNNN.scn replays
// it with `loom_sim fly`. Results are gathered in flight order, so the
// output is the same for a seed whatever --jobs is.
#pragma once
#include <cstdint>
#include <string>

#include "host_sim/app/cli_args.hpp"
#include "host_sim/flight/scenario.hpp"

namespace loom::host {

// The scenario text of flight `index` of a campaign seeded `seed`.
std::string campaign_flight_text(int index, std::uint32_t seed, double fps_hz);

int run_campaign_command(const CliArgs& args, const std::string& default_data_dir);

}  // namespace loom::host
