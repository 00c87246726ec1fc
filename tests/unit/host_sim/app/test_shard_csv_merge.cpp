// The one CSV merger of the shards (host_sim/app/shard_csv_merge.hpp): the
// whole run's file from its shards' rows, byte for byte; a truncated,
// foreign or misplaced part refused with its file and line.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "host_sim/app/shard_csv_merge.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

using loom::host::CsvShardPart;
using loom::test::TempFolder;

// The whole run's file: items 0..5, item 2 with no row, items 1 and 4 with two.
const char* const kHeader = "flight,name,error\n";
const char* const kRows[] = {"0,a,", "1,b,", "1,b2,", "3,d,x, with commas", "4,e,", "4,e2,", "5,f,"};
const long long kItems = 6;

std::string whole() {
  std::string text = kHeader;
  for (const char* r : kRows) text += std::string(r) + "\n";
  return text;
}

// What shard k of n writes: the header and its items' rows.
std::string part(int k, int n) {
  std::string text = kHeader;
  for (const char* r : kRows) {
    long long item = 0;
    REQUIRE(loom::host::first_field_item(r, &item));
    if (loom::host::ShardSpec{k, n}.owns(item, kItems)) text += std::string(r) + "\n";
  }
  return text;
}

// Merges the given texts as shards 1..n; "" and *merged, or the error.
std::string merge(const TempFolder& dir, const std::vector<std::string>& texts, std::string* merged) {
  std::vector<CsvShardPart> parts;
  const int n = int(texts.size());
  for (int k = 1; k <= n; ++k) {
    const std::string name = "part" + std::to_string(k) + ".csv";
    REQUIRE(dir.write(name, texts[std::size_t(k - 1)]));
    parts.push_back(CsvShardPart{dir.file(name), {k, n}});
  }
  std::string error;
  return loom::host::merge_shard_csv_text(parts, kItems, loom::host::first_field_item, merged, &error) ? "" : error;
}

}  // namespace

TEST_CASE("csv merge: the shards' rows give the whole run's file, byte for byte") {
  TempFolder dir;
  REQUIRE(dir.ok());
  for (int n : {1, 2, 3, 4, 7}) {
    std::vector<std::string> texts;
    for (int k = 1; k <= n; ++k) texts.push_back(part(k, n));
    std::string merged;
    const std::string error = merge(dir, texts, &merged);
    CHECK_MESSAGE(error.empty(), error);
    CHECK(merged == whole());
  }
  std::string merged;
  CHECK(merge(dir, {kHeader, kHeader}, &merged).empty());  // no rows at all: the header
  CHECK(merged == kHeader);
  // The parts in any order: the rows go by item.
  std::vector<CsvShardPart> backwards;
  for (int k = 3; k >= 1; --k) {
    const std::string name = "back" + std::to_string(k) + ".csv";
    REQUIRE(dir.write(name, part(k, 3)));
    backwards.push_back(CsvShardPart{dir.file(name), {k, 3}});
  }
  std::string error_backwards;
  REQUIRE(loom::host::merge_shard_csv_text(backwards, kItems, loom::host::first_field_item, &merged, &error_backwards));
  CHECK(merged == whole());
  std::vector<CsvShardPart> parts = {{dir.file("part1.csv"), {1, 2}}, {dir.file("part2.csv"), {2, 2}}};
  REQUIRE(dir.write("part1.csv", part(1, 2)));
  REQUIRE(dir.write("part2.csv", part(2, 2)));
  std::string error;
  REQUIRE(loom::host::merge_shard_csvs(parts, kItems, loom::host::first_field_item, dir.file("out.csv"), &error));
  std::string written;
  std::FILE* f = std::fopen(dir.file("out.csv").c_str(), "rb");
  REQUIRE(f != nullptr);
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) written.push_back(char(c));
  std::fclose(f);
  CHECK(written == whole());
}

TEST_CASE("csv merge: a truncated, foreign or misplaced part is refused, naming its file and line") {
  TempFolder dir;
  REQUIRE(dir.ok());
  std::string merged;
  const std::string p1 = part(1, 2), p2 = part(2, 2);
  const auto refused = [&](const std::vector<std::string>& texts, const char* expected) {
    const std::string error = merge(dir, texts, &merged);
    CHECK_MESSAGE(error.find(expected) != std::string::npos, error, " (expected: ", expected, ")");
  };
  refused({p1, p2.substr(0, p2.size() - 3)}, "part2.csv: its last line is not ended (truncated)");
  refused({p1, ""}, "part2.csv: empty");
  refused({p1, "flight,name\n1,b\n"}, "part2.csv: its header is not");
  refused({p1, p2 + "\n"}, "an empty row");
  refused({p1, std::string(kHeader) + "3,d\n"}, "part2.csv:2: 2 fields, the header has 3");
  refused({p1, std::string(kHeader) + "2,c,\n"}, "part2.csv:2: item 2 is not shard 2/2's");  // 2/2 has 3 to 5
  refused({p1, std::string(kHeader) + "7,c,\n"}, "part2.csv:2: no work item of the run (0 to 5)");
  refused({p1, std::string(kHeader) + "x,c,\n"}, "no work item");
  refused({p1, std::string(kHeader) + "4,e,\n3,d,\n"}, "part2.csv:3: item 3 after item 4 (rows out of order)");
  refused({p1, std::string("\0\0\0garbage", 10)}, "part2.csv");
  CHECK_FALSE(merge(dir, {p1, p2}, &merged).size());  // the control: the same parts whole merge
}
