// --shard K/N (host_sim/app/shard_spec.hpp, docs/closed-loop.md, "Sharding
// and merging"): the parser takes K/N with 1 <= K <= N and nothing else,
// and every item belongs to exactly one shard.
#include <doctest/doctest.h>

#include <string>
#include <vector>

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

TEST_CASE("shard spec: every item belongs to exactly one shard, round robin") {
  for (int n : {1, 2, 3, 4, 7}) {
    for (long total : {0L, 1L, 5L, 8L, 120L}) {
      long owned = 0;
      for (long i = 0; i < total; ++i) {
        int owners = 0;
        for (int k = 1; k <= n; ++k) owners += ShardSpec{k, n}.owns(i) ? 1 : 0;
        CHECK(owners == 1);
        CHECK(ShardSpec{int(i % n) + 1, n}.owns(i));
      }
      for (int k = 1; k <= n; ++k) owned += ShardSpec{k, n}.owned_of(total);
      CHECK(owned == total);
    }
  }
  CHECK(ShardSpec{3, 4}.owned_of(2) == 0);
  CHECK(ShardSpec{2, 4}.owned_of(120) == 30);
  CHECK_FALSE(ShardSpec{1, 4}.owns(-4));
}
