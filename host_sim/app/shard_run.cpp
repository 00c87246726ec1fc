// See shard_run.hpp.
#include "host_sim/app/shard_run.hpp"

#include "host_sim/app/shard_manifest.hpp"

namespace loom::host {

int start_shard_run(const CliArgs& args, const char* command, const std::string& out_dir, ShardSpec* shard) {
  std::string error;
  if (!shard_of_args(args, shard, &error)) return command_error(command, error, 2);
  if (!args.has(kShardOption.name)) return 0;
  if (out_dir.empty()) return command_error(command, "--shard needs --out OUT (the shard's folder, for merge)", 2);
  if (!shard_folder_fresh(out_dir, &error)) return command_error(command, error, 1);
  return 0;
}

bool finish_shard_run(const CliArgs& args, const char* command, const std::string& out_dir, const ShardSpec& shard,
                      const ShardRunFacts& facts, std::string* error) {
  if (!args.has(kShardOption.name)) return true;
  ShardManifest m;
  m.command = command;
  m.options = result_options(args);
  m.textures = facts.textures;
  m.shard = shard;
  m.items = facts.items;
  m.host_jobs = facts.jobs;
  m.host_wall_s = facts.wall_s;
  return write_shard_manifest(out_dir, m, error);
}

std::string shard_note(const ShardSpec& shard, long long total, const char* unit) {
  return "shard " + shard.text() + ": " + std::to_string(shard.owned_of(total)) + " of the run's " +
         std::to_string(total) + " " + unit +
         " (docs/closed-loop.md, \"Sharding and merging\"); loom_sim merge combines the shards";
}

}  // namespace loom::host
