// What `loom_sim merge` does for every command (docs/closed-loop.md,
// "Sharding and merging"): the shards' folders read and checked as one
// run's, their CSVs merged, their other files copied; each command's own
// merge (campaign_merge.cpp, ...) adds its figures up and writes its report.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "host_sim/app/shard_csv_merge.hpp"
#include "host_sim/app/shard_manifest.hpp"

namespace loom::host {

struct ShardFolder {
  std::string dir;
  ShardManifest manifest;
};

// Reads each folder's manifest and checks that they are every shard of one
// run, once: the same command, options, textures, work items and N, each K
// of 1..N given once; every file as its manifest lists it. Sorted by K.
// False with the reason (naming the folders).
bool read_shard_set(const std::vector<std::string>& dirs, std::vector<ShardFolder>* shards, std::string* error);

// The run's options as its shards recorded them, with --out out_dir: the
// command line to read the run's settings from with the command's own parser.
std::vector<std::string> run_options(const std::vector<ShardFolder>& shards, const std::string& out_dir);

// Every shard's totals file `name`, read by `read` and added up by the
// totals' add_totals (campaign_report.hpp, encounter_report.hpp).
template <typename Totals>
bool sum_shard_totals(const std::vector<ShardFolder>& shards, const std::string& name,
                      bool (*read)(const std::string&, Totals*, std::string*), Totals* sum, std::string* error) {
  for (const ShardFolder& s : shards) {
    Totals t;
    if (!read(s.dir + "/" + name, &t, error)) return false;
    add_totals(t, sum);
  }
  return true;
}

// The file `name` of every shard, for merge_shard_csvs.
std::vector<CsvShardPart> csv_parts(const std::vector<ShardFolder>& shards, const std::string& name);
// merge_shard_csvs of `name` from every shard into out_dir/name, rows by their first field.
bool merge_indexed_csv(const std::vector<ShardFolder>& shards, const std::string& name, const std::string& out_dir,
                       std::string* error);

// Copies shard_dir/path to out_dir/path (its folders made). False with the reason.
bool copy_shard_file(const std::string& shard_dir, const std::string& path, const std::string& out_dir,
                     std::string* error);
// Copies every file of every shard that `handled` does not claim (the
// command merged, regenerated or chose it), each from the one shard that
// wrote it; a path two shards wrote is refused (the split gave each item to
// one shard, so their own files never meet).
bool copy_unclaimed_files(const std::vector<ShardFolder>& shards, const std::function<bool(const std::string&)>& handled,
                          const std::string& out_dir, std::string* error);

// The host facts of the merged report: the longest shard's wall time per
// part of the run (the time the shards take side by side), the shards' jobs summed.
std::vector<double> longest_wall_s(const std::vector<ShardFolder>& shards);
int summed_jobs(const std::vector<ShardFolder>& shards);
// The line a merged report carries: what it was merged from, and which of
// its figures are the shards' hosts' (`host_figures`) rather than the run's.
std::string merge_note(const std::vector<ShardFolder>& shards, const std::string& host_figures);

}  // namespace loom::host
