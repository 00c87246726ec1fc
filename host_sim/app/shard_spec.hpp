// One shard of a long run's work items, `--shard K/N` (docs/closed-loop.md,
// "Sharding and merging"): item i (0-based: a campaign's flight, an
// encounter, a fault flight, a frontal clip) belongs to shard (i mod N) + 1.
// Round robin rather than blocks: the items' kinds cycle with the index
// (indoor / outdoor, the encounter geometries, the fault kinds), so every
// shard gets a like share of the slow ones. Each item draws its world from
// its own index, so a shard computes exactly what the whole run computes
// for the items it owns.
#pragma once
#include <string>

#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// The largest N: more shards than that is a typo, not a cluster.
inline constexpr int kMaxShardCount = 100000;

struct ShardSpec {
  int index = 1;  // K, 1-based
  int count = 1;  // N
  bool owns(long item) const { return item >= 0 && item % count == index - 1; }
  // The items of [0, total) this shard owns.
  long owned_of(long total) const { return total >= index ? (total - index) / count + 1 : 0; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
  bool operator==(const ShardSpec& o) const { return index == o.index && count == o.count; }
};

// "K/N" with 1 <= K <= N <= kMaxShardCount, both whole decimal numbers
// (digits only): "" and *spec set, else why not (in the user's terms, the
// text quoted).
std::string parse_shard_spec(const std::string& text, ShardSpec* spec);

// The option's table entry, for the commands that take it.
inline constexpr OptionSpec kShardOption =
    text_option("--shard", "K/N: this run does shard K of N of the work items; loom_sim merge combines them");

// The --shard of a checked command line: false with the reason when its
// value is not K/N; *spec is 1/1 (the whole run) when it is not given.
bool shard_of_args(const CliArgs& args, ShardSpec* spec, std::string* error);

}  // namespace loom::host
