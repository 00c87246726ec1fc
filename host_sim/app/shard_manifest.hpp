// The manifest of a shard's output folder, OUT/shard.manifest
// (docs/closed-loop.md, "Sharding and merging"): what ran (the command, the
// options that choose its results, the textures it found, K/N, the work
// items of the whole run), the host's facts (jobs and wall times: reported
// by the merge, never compared) and every file the run wrote with its size
// and checksum. From it `loom_sim merge` refuses a set of folders that are
// not the shards of one run, and a file truncated or changed since the run.
// The last line checksums the lines before it, so a damaged manifest is
// refused too.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/shard_spec.hpp"

namespace loom::host {

inline constexpr const char* kShardManifestName = "shard.manifest";

// Options that change where a run writes, how fast or how it shows its
// progress, never what it computes; the textures are compared as found.
inline constexpr std::initializer_list<const char*> kHostOnlyOptions = {"--out",  "--jobs",     "--shard",
                                                                        "--data", "--textures", "--no-progress"};

struct ShardFile {
  std::string path;  // relative to the folder
  long long bytes = 0;
  std::uint64_t checksum = 0;  // FNV-1a, 64 bits
};

struct ShardManifest {
  std::string command;               // "campaign"
  std::vector<std::string> options;  // "--seed 7101", sorted: the options that choose the results
  std::string textures;              // the textures folder used; "" the procedural patterns
  ShardSpec shard;
  long long items = 0;               // work items of the whole run
  int host_jobs = 1;                 // host facts
  std::vector<double> host_wall_s;   // one per part of the run (per seed for --stacked)
  std::vector<ShardFile> files;      // sorted by path
};

// The options of `args` that choose its results ("--name" or "--name
// value"), those of kHostOnlyOptions left out, sorted.
std::vector<std::string> result_options(const CliArgs& args);

// A shard writes into a new or empty folder, so that every file in it is
// its own (merge takes them all): false, naming the folder, otherwise.
bool shard_folder_fresh(const std::string& dir, std::string* error);

// Lists every file under `dir` (sizes, checksums) into the manifest and
// writes it as dir/shard.manifest. False with the reason.
bool write_shard_manifest(const std::string& dir, ShardManifest manifest, std::string* error);
// False with the reason (no manifest: not a shard's folder; truncated, damaged, another format).
bool read_shard_manifest(const std::string& dir, ShardManifest* manifest, std::string* error);
// Every file listed is there with its size and checksum, and no file is
// there that is not listed. False naming the first that is not so.
bool verify_shard_files(const std::string& dir, const ShardManifest& manifest, std::string* error);

// FNV-1a over `bytes`.
std::uint64_t fnv1a_64(const std::string& bytes);

// The stored options as a command line to check and read with the
// command's own table: "loom_sim COMMAND OPTIONS...".
class StoredCommandLine {
 public:
  StoredCommandLine(const std::string& command, const std::vector<std::string>& options);
  StoredCommandLine(const StoredCommandLine&) = delete;
  StoredCommandLine& operator=(const StoredCommandLine&) = delete;
  CliArgs args() const { return CliArgs(static_cast<int>(pointers_.size()), pointers_.data(), 2); }

 private:
  std::vector<std::string> words_;
  mutable std::vector<char*> pointers_;  // CliArgs reads argv as char**
};

}  // namespace loom::host
