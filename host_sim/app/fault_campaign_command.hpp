// `loom_sim fault-campaign --injections N --seed S [--jobs J] [--out DIR]`:
// every fault kind injected N times into short closed-loop flights, each
// checked for its safe state within its bound (host_sim/flight/fault_campaign.hpp,
// docs/faults.md, "Campaign"). Prints the table per kind; OUT/summary.txt
// and OUT/injections.csv with --out. Exit 0 when every injection passed,
// 1 when one failed or a flight could not fly, 2 on a usage error.
// `--stacked [--seeds K]`: two or three faults at once, every pair of
// kinds and the named triples, N flights each per seed, judged for the
// safe state within bound (host_sim/flight/stacked_campaign.hpp,
// docs/faults.md, "Stacked faults"); the same files, the same exit status.
// `--shard K/N` (needs --out): the K-th of N blocks of the run's flights (in
// flight order, over the seeds with --stacked); docs/closed-loop.md, "Sharding and merging".
#pragma once
#include <string>
#include <vector>

#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/shard_merge.hpp"

namespace loom::host {

int run_fault_campaign_command(const CliArgs& args, const std::string& default_data_dir);
// `loom_sim merge` of fault-campaign shards (`--shard K/N`, either mode;
// docs/closed-loop.md, "Sharding and merging"): injections.csv merged, the
// table printed from the shards' records in flight order into summary.txt.
// The run's exit status (1 when a flight failed), 1 with the reason said
// when a file cannot be merged.
int merge_fault_campaign_shards(const std::vector<ShardFolder>& shards, const std::string& out_dir);

}  // namespace loom::host
