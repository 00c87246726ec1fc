// See shard_spec.hpp.
#include "host_sim/app/shard_spec.hpp"

namespace loom::host {
namespace {

// A whole number of digits only ("007" is 7; no sign, blank or fraction),
// at most 9 digits so that it fits an int. False when it is not one.
bool parse_count(const std::string& text, int* out) {
  if (text.empty() || text.size() > 9) return false;
  int v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  *out = v;
  return true;
}

}  // namespace

std::string parse_shard_spec(const std::string& text, ShardSpec* spec) {
  const std::string given = "--shard " + text + ": ";
  const std::string usage = "give --shard K/N, shard K of N, 1 <= K <= N <= " + std::to_string(kMaxShardCount) +
                            " (e.g. --shard 2/4)";
  const std::size_t slash = text.find('/');
  int k = 0, n = 0;
  if (slash == std::string::npos || !parse_count(text.substr(0, slash), &k) ||
      !parse_count(text.substr(slash + 1), &n))
    return given + "not K/N; " + usage;
  if (n < 1 || n > kMaxShardCount) return given + "N must be 1 to " + std::to_string(kMaxShardCount) + "; " + usage;
  if (k < 1 || k > n) return given + "K must be 1 to N (" + std::to_string(n) + "); " + usage;
  spec->index = k;
  spec->count = n;
  return "";
}

bool shard_of_args(const CliArgs& args, ShardSpec* spec, std::string* error) {
  *spec = ShardSpec{};
  if (!args.has(kShardOption.name)) return true;
  const std::string why = parse_shard_spec(args.get(kShardOption.name, ""), spec);
  if (why.empty()) return true;
  *error = why;
  return false;
}

}  // namespace loom::host
