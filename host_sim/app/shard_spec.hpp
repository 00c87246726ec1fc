// One shard of a long run's work items, `--shard K/N` (docs/closed-loop.md,
// "Sharding and merging"): of T items (0-based: a campaign's flight, an
// encounter, a fault flight, a frontal clip), shard K owns the block
// [floor((K-1) T / N), floor(K T / N)). Blocks rather than round robin:
// the items' kinds cycle with the index (a campaign's flight i hovers when
// i mod 4 = 3 and is indoors when i is even; the encounter geometries, the
// fault kinds), so with i mod N the shards of N = 2 or 4 would each get one
// kind (one of 4 all the short hover flights); a block of consecutive items
// gets every kind in its share. Each item draws its world from its own
// index, so a shard computes exactly what the whole run computes for the
// items it owns.
#pragma once
#include <string>

#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// The largest N: more shards than that is a typo, not a cluster.
inline constexpr int kMaxShardCount = 100000;

struct ShardSpec {
  int index = 1;  // K, 1-based
  int count = 1;  // N
  // The first item of this shard's block of [0, total), and the block's size.
  long long first_of(long long total) const { return (index - 1) * total / count; }
  long long owned_of(long long total) const { return index * total / count - first_of(total); }
  bool owns(long long item, long long total) const {
    return item >= first_of(total) && item < first_of(total) + owned_of(total);
  }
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
