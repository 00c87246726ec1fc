// `loom_sim merge --out DIR SHARD_DIR...`: the output of one run from the
// folders of its shards (`--shard K/N` of campaign, encounters,
// fault-campaign and frontal-eval; docs/closed-loop.md, "Sharding and
// merging"). The folders must be every shard of one run, once, with every
// file as its manifest lists it; else nothing is written and the reason
// is said. Exit status: the merged run's (as the run itself would end), 2
// for its command line, 1 when the shards are refused or a file cannot be
// merged or written.
#pragma once
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

int run_merge_command(const CliArgs& args);

}  // namespace loom::host
