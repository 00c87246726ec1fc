// `loom_sim campaign --flights N --seed S --out OUT [--jobs J]`: the
// paper's Tables 1 and 3 in simulation (seed 000, section 5.3-5.4) over
// the flights of host_sim/flight/campaign.hpp. Untextured walls and
// pillars are reported in a class of their own and left out of
// detection_accuracy (they are in the flights, so a flight with one counts
// in avoidance_success like any other). Results are gathered in flight
// order, so the output is the same for a seed whatever --jobs is.
#pragma once
#include <string>
#include <vector>

#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/shard_merge.hpp"

namespace loom::host {

int run_campaign_command(const CliArgs& args, const std::string& default_data_dir);
// `loom_sim merge` of campaign shards (`--shard K/N`, docs/closed-loop.md,
// "Sharding and merging"): flights.csv and obstacles.csv merged, the totals
// added up, the plots of the flights the whole run plots, summary.txt; the
// run's exit status (1 when a flight could not fly), 1 with the reason said
// when a file cannot be merged.
int merge_campaign_shards(const std::vector<ShardFolder>& shards, const std::string& out_dir);

}  // namespace loom::host
