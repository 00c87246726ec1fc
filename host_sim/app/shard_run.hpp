// The shard side of `--shard K/N` for the commands that take it
// (docs/closed-loop.md, "Sharding and merging"): before the run, the option
// read and the output folder proved new or empty; after it, the folder's
// manifest (shard_manifest.hpp) written last, over every file the run wrote.
#pragma once
#include <string>
#include <vector>

#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/shard_spec.hpp"

namespace loom::host {

// The run's shard (1/1 without --shard); 0 when it can run, else the
// command's exit status with the reason said: 2 for a bad --shard value or
// --shard without --out, 1 for an output folder that is not new or empty.
int start_shard_run(const CliArgs& args, const char* command, const std::string& out_dir, ShardSpec* shard);

// What the manifest records of the finished run: the work items of the
// whole run, the textures used, the host's jobs and wall times.
struct ShardRunFacts {
  long long items = 0;
  std::string textures;
  int jobs = 1;
  std::vector<double> wall_s;
};
// With --shard, writes OUT/shard.manifest; without, nothing. False with the reason.
bool finish_shard_run(const CliArgs& args, const char* command, const std::string& out_dir, const ShardSpec& shard,
                      const ShardRunFacts& facts, std::string* error);

// "shard K/N: M of the run's T UNIT (docs/closed-loop.md, "Sharding and
// merging"); loom_sim merge combines the shards" for a shard's report.
std::string shard_note(const ShardSpec& shard, long long total, const char* unit);

}  // namespace loom::host
