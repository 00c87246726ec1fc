// See merge_command.hpp.
#include "host_sim/app/merge_command.hpp"

#include <climits>
#include <cstdlib>
#include <cstring>

#include "host_sim/app/campaign_command.hpp"
#include "host_sim/app/encounters_command.hpp"
#include "host_sim/app/fault_campaign_command.hpp"
#include "host_sim/app/frontal_eval_command.hpp"
#include "host_sim/app/shard_merge.hpp"
#include "host_sim/replay/output_files.hpp"

namespace loom::host {
namespace {

constexpr OptionSpec kMergeOptions[] = {
    text_option("--out", "the merged output folder"),
};

struct Merger {
  const char* command;
  int (*merge)(const std::vector<ShardFolder>& shards, const std::string& out_dir);
};
constexpr Merger kMergers[] = {
    {"campaign", merge_campaign_shards},
    {"encounters", merge_encounter_shards},
    {"fault-campaign", merge_fault_campaign_shards},
    {"frontal-eval", merge_frontal_eval_shards},
};

std::string real_path(const std::string& path) {
  char resolved[PATH_MAX];
  return ::realpath(path.c_str(), resolved) != nullptr ? std::string(resolved) : path;
}

// "" when out_dir (claimed, so it exists) is not a shard's folder nor inside one.
std::string overlap(const std::string& out_dir, const std::vector<ShardFolder>& shards) {
  const std::string out = real_path(out_dir) + "/";
  for (const ShardFolder& s : shards) {
    const std::string dir = real_path(s.dir) + "/";
    if (out.compare(0, dir.size(), dir) == 0)
      return "--out " + out_dir + " is the shard folder " + s.dir + " or inside it; merge into a folder of its own";
  }
  return "";
}

}  // namespace

int run_merge_command(const CliArgs& args) {
  // The options and their values, then the operands: the shard folders.
  std::vector<std::string> options, dirs;
  const std::vector<std::string> words = args.words();
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (words[i].compare(0, 2, "--") != 0) {
      dirs.push_back(words[i]);
      continue;
    }
    options.push_back(words[i]);
    if (words[i] == "--out" && i + 1 < words.size() && words[i + 1].compare(0, 2, "--") != 0)
      options.back() += " " + words[++i];
  }
  const StoredCommandLine line("merge", options);
  const CliArgs merge_args = line.args();
  const std::string bad = merge_args.check({kMergeOptions});
  if (!bad.empty()) return command_error("merge", bad, 2);
  const std::string out_dir = merge_args.get("--out", "");
  if (out_dir.empty() || dirs.empty())
    return command_error("merge", "--out DIR and the shard folders are required: loom_sim merge --out DIR SHARD_DIR...",
                         2);
  std::vector<ShardFolder> shards;
  std::string error;
  if (!read_shard_set(dirs, &shards, &error)) return command_error("merge", error, 1);
  const Merger* merger = nullptr;
  for (const Merger& m : kMergers)
    if (shards.front().manifest.command == m.command) merger = &m;
  if (merger == nullptr)
    return command_error("merge", shards.front().dir + ": command '" + shards.front().manifest.command +
                                      "' has no merge (campaign, encounters, fault-campaign, frontal-eval)",
                         1);
  if (!claim_output_folder(out_dir, &error)) return command_error("merge", error, 1);
  const std::string why = overlap(out_dir, shards);
  if (!why.empty()) return command_error("merge", why, 2);
  return merger->merge(shards, out_dir);
}

}  // namespace loom::host
