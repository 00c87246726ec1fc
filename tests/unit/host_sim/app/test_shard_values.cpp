// The shards' value files (host_sim/app/shard_values.hpp): numbers read
// back to the same bits, and a truncated or malformed file refused with
// its line named.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "host_sim/app/shard_values.hpp"

namespace {

using loom::host::ValueReader;
using loom::host::ValueWriter;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("shard values: doubles, integers and text read back exactly") {
  const std::vector<double> reals = {0.1, 1.0 / 3.0, -0.0, 4.9e-324, 1.7976931348623157e308, 2.5, -1e-310,
                                     std::numeric_limits<double>::infinity(), 123456.789012345678};
  ValueWriter w;
  w.reals("r", reals);
  w.real("one", 0.30000000000000004);
  w.integer("n", -9007199254740993LL);
  w.integers("ints", {0, 4294967295LL, -1});
  REQUIRE(w.text("name", "a b  c"));
  REQUIRE(w.text("empty", ""));
  CHECK_FALSE(w.text("bad", "two\nlines"));
  ValueReader r;
  std::string error;
  REQUIRE_MESSAGE(r.parse(w.str(), "t", &error), error);
  std::vector<double> back;
  REQUIRE(r.reals("r", &back, &error));
  REQUIRE(back.size() == reals.size());
  for (std::size_t i = 0; i < reals.size(); ++i) CHECK(same_bits(back[i], reals[i]));
  double one = 0;
  REQUIRE(r.real("one", &one, &error));
  CHECK(same_bits(one, 0.30000000000000004));
  long long n = 0;
  REQUIRE(r.integer("n", &n, &error));
  CHECK(n == -9007199254740993LL);
  std::vector<long long> ints;
  REQUIRE(r.integers("ints", &ints, &error));
  CHECK(ints == std::vector<long long>{0, 4294967295LL, -1});
  std::string text;
  REQUIRE(r.text("name", &text, &error));
  CHECK(text == "a b  c");
  REQUIRE(r.text("empty", &text, &error));
  CHECK(text.empty());
  CHECK_FALSE(r.text("bad", &text, &error));  // never written
  CHECK(error.find("no 'bad' line") != std::string::npos);
}

TEST_CASE("shard values: a truncated or malformed text is refused, naming the source and the line") {
  ValueReader r;
  std::string error;
  CHECK_FALSE(r.parse("a 1\nb 2", "F", &error));
  CHECK(error == "F: line 2 is not ended (the file is truncated)");
  CHECK_FALSE(r.parse("a 1\n\n", "F", &error));
  CHECK(error.find("line 2 has no name") != std::string::npos);
  REQUIRE(r.parse("a 1\na 2\nx 1.5\nv 3 1 2\nw 1 zz\n", "F", &error));
  long long v = 0;
  CHECK_FALSE(r.integer("a", &v, &error));
  CHECK(error.find("given twice (lines 1 and 2)") != std::string::npos);
  CHECK_FALSE(r.integer("x", &v, &error));
  CHECK(error.find("line 3: 'x' is not a whole number") != std::string::npos);
  std::vector<double> values;
  CHECK_FALSE(r.reals("v", &values, &error));
  CHECK(error.find("does not hold its count") != std::string::npos);
  CHECK_FALSE(r.reals("w", &values, &error));
  CHECK(error.find("zz is not a number") != std::string::npos);
  CHECK(r.all("a") == std::vector<std::string>{"1", "2"});
}
