// --shard K/N (host_sim/app/shard_spec.hpp, docs/closed-loop.md, "Sharding
// and merging"): the parser takes K/N with 1 <= K <= N and nothing else,
// every item belongs to exactly one shard, each command that takes the
// option refuses a bad value as a usage error (2) before any work, and so
// does merge its own command line.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "host_sim/app/campaign_command.hpp"
#include "host_sim/app/encounters_command.hpp"
#include "host_sim/app/fault_campaign_command.hpp"
#include "host_sim/app/frontal_eval_command.hpp"
#include "host_sim/app/merge_command.hpp"
#include "host_sim/app/shard_manifest.hpp"
#include "host_sim/app/shard_spec.hpp"

namespace {

using loom::host::parse_shard_spec;
using loom::host::ShardSpec;

bool parses(const std::string& text, ShardSpec* spec = nullptr) {
  ShardSpec s;
  const bool ok = parse_shard_spec(text, &s).empty();
  if (spec != nullptr) *spec = s;
  return ok;
}

// The exit status of a command given these options (its entry point, as loom_sim's main calls it).
int run(const char* command, const std::vector<std::string>& options) {
  const loom::host::StoredCommandLine line(command, options);
  const loom::host::CliArgs args = line.args();
  const std::string c = command;
  if (c == "campaign") return loom::host::run_campaign_command(args, "");
  if (c == "encounters") return loom::host::run_encounters_command(args, "");
  if (c == "fault-campaign") return loom::host::run_fault_campaign_command(args, "");
  if (c == "merge") return loom::host::run_merge_command(args);
  return loom::host::run_frontal_eval_command(args, "");
}

}  // namespace

TEST_CASE("shard spec: K/N with 1 <= K <= N is read, its numbers whole") {
  ShardSpec s;
  REQUIRE(parses("2/4", &s));
  CHECK(s.index == 2);
  CHECK(s.count == 4);
  CHECK(s.text() == "2/4");
  REQUIRE(parses("1/1", &s));
  CHECK(s == ShardSpec{});
  REQUIRE(parses("4/4", &s));
  CHECK(s.index == 4);
  REQUIRE(parses("100000/100000", &s));
  CHECK(s.count == loom::host::kMaxShardCount);
}

TEST_CASE("shard spec: anything but K/N in range is refused, saying why") {
  for (const char* bad : {"0/4", "5/4", "x", "2/0", "", "/", "1/", "/4", "-1/4", "1/-4", "+1/4", "1/4 ", " 1/4",
                          "1.5/4", "1e1/20", "1/4/4", "1//4", "0x1/4", "1/100001", "9999999999/1", "1\\4"}) {
    ShardSpec s;
    const std::string why = parse_shard_spec(bad, &s);
    CHECK_MESSAGE(!why.empty(), bad);
    CHECK(why.find(std::string("--shard ") + bad + ":") == 0);
    CHECK(why.find("K/N") != std::string::npos);
    CHECK(s == ShardSpec{});  // left as it was
  }
  ShardSpec s;
  CHECK(parse_shard_spec("5/4", &s).find("K must be 1 to N (4)") != std::string::npos);
  CHECK(parse_shard_spec("2/0", &s).find("N must be 1 to") != std::string::npos);
}

TEST_CASE("shard spec: every item belongs to exactly one shard, in blocks of consecutive items") {
  for (int n : {1, 2, 3, 4, 7}) {
    for (long long total : {0LL, 1LL, 5LL, 8LL, 40LL, 120LL}) {
      long long owned = 0, next = 0;
      for (int k = 1; k <= n; ++k) {
        const ShardSpec s{k, n};
        CHECK(s.first_of(total) == next);  // each block starts where the one before ends
        next += s.owned_of(total);
        owned += s.owned_of(total);
        CHECK(s.owned_of(total) >= total / n);  // sizes differ by one at most
        CHECK(s.owned_of(total) <= total / n + 1);
      }
      CHECK(owned == total);
      for (long long i = 0; i < total; ++i) {
        int owners = 0;
        for (int k = 1; k <= n; ++k) owners += ShardSpec{k, n}.owns(i, total) ? 1 : 0;
        CHECK(owners == 1);
      }
    }
  }
  // 40 campaign flights in 4: 10 consecutive each, so every shard has indoor, outdoor and hover flights.
  CHECK(ShardSpec{2, 4}.first_of(40) == 10);
  CHECK(ShardSpec{2, 4}.owned_of(40) == 10);
  CHECK(ShardSpec{2, 4}.owned_of(2) == 1);  // 2 items in 4: shards 2 and 4 have one each
  CHECK(ShardSpec{3, 4}.owned_of(2) == 0);
  CHECK_FALSE(ShardSpec{1, 4}.owns(-1, 8));
  CHECK_FALSE(ShardSpec{4, 4}.owns(8, 8));
}

TEST_CASE("shard spec: the four commands refuse a bad --shard with status 2 before any work") {
  const std::string out = "/dev/null/loom-unwritable";  // nothing could be written: no work can start
  for (const char* bad : {"0/4", "5/4", "x", "2/0"}) {
    CHECK(run("campaign", {"--flights 2", "--out " + out, std::string("--shard ") + bad}) == 2);
    CHECK(run("encounters", {"--n 2", "--out " + out, std::string("--shard ") + bad}) == 2);
    CHECK(run("fault-campaign", {"--injections 1", "--seed 1", "--out " + out, std::string("--shard ") + bad}) == 2);
    CHECK(run("frontal-eval", {"--seeds 1", "--out " + out, std::string("--shard ") + bad}) == 2);
  }
  // A shard's output is for merge: it needs a folder.
  CHECK(run("fault-campaign", {"--injections 1", "--seed 1", "--shard 1/2"}) == 2);
  // And the options that would make its share mean something else.
  CHECK(run("encounters", {"--n 2", "--out " + out, "--only 1", "--shard 1/2"}) == 2);
  CHECK(run("campaign", {"--print-flight 1", "--shard 1/2"}) == 2);
  // The control: a good value gets past the check, to the unwritable folder (1).
  CHECK(run("campaign", {"--flights 2", "--out " + out, "--shard 1/2"}) == 1);
}

TEST_CASE("shard spec: merge refuses its own bad command line (2) and folders that are no shards (1)") {
  CHECK(run("merge", {}) == 2);
  CHECK(run("merge", {"--out"}) == 2);                // --out without its folder
  CHECK(run("merge", {"--out /tmp/loom-never"}) == 2);  // no shard folders
  CHECK(run("merge", {"--outt /tmp/loom-never", "--x y"}) == 2);
  CHECK(run("merge", {"--out /tmp/loom-never", "--out /tmp/loom-never2"}) == 2);
  // Operands that are not shard folders: refused, nothing written.
  const loom::host::StoredCommandLine line("merge", {"--out /tmp/loom-merge-never", "/nonexistent-shard"});
  CHECK(loom::host::run_merge_command(line.args()) == 1);
  std::FILE* f = std::fopen("/tmp/loom-merge-never", "r");
  CHECK(f == nullptr);
  if (f != nullptr) std::fclose(f);
}
