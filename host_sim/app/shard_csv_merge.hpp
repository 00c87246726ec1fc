// One CSV of the whole run from its shards' (docs/closed-loop.md,
// "Sharding and merging"): each shard wrote the rows of its own work items
// under the run's header, in item order, so the whole run's file is the
// header and every shard's rows sorted by item (the rows of one item keep
// the order its shard wrote them in). Byte for byte the file one run writes.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "host_sim/app/shard_spec.hpp"

namespace loom::host {

struct CsvShardPart {
  std::string path;
  ShardSpec shard;
};

// The work item a row belongs to; false when the row names none.
using CsvRowItem = std::function<bool(const std::string& row, long long* item)>;
// The first field as a whole number (flights.csv, encounters.csv, ...).
bool first_field_item(const std::string& row, long long* item);

// The header and the parts' rows in item order, as text. False, naming the
// file and the line, for: a part that is empty or does not end in a newline
// (truncated), a header unlike the first part's, an empty row, a row with
// fewer fields than the header (its last field may hold commas), a row whose
// item is not its shard's or not below `items`, rows out of item order.
bool merge_shard_csv_text(const std::vector<CsvShardPart>& parts, long long items, const CsvRowItem& item_of,
                          std::string* merged, std::string* error);
// The same, written as out_path.
bool merge_shard_csvs(const std::vector<CsvShardPart>& parts, long long items, const CsvRowItem& item_of,
                      const std::string& out_path, std::string* error);

// The records of merged rows (a header, then one row per work item): each
// row read by `read`, every item 0..items-1 once and in order, else false
// naming the first item missing or the row that is not a record.
template <typename Record>
bool read_item_rows(const std::string& csv, long long items, bool (*read)(const std::string&, Record*),
                    std::vector<Record>* records, std::string* error) {
  records->clear();
  std::size_t start = csv.find('\n');
  long long expected = 0;
  while (start != std::string::npos && start + 1 < csv.size()) {
    const std::size_t end = csv.find('\n', start + 1);
    const std::string row = csv.substr(start + 1, end == std::string::npos ? std::string::npos : end - start - 1);
    start = end;
    long long item = -1;
    Record r;
    if (!first_field_item(row, &item) || item != expected) {
      *error = "the shards' records have no item " + std::to_string(expected) + " (a shard's records lost rows)";
      return false;
    }
    if (!read(row, &r)) {
      *error = "item " + std::to_string(item) + ": not a record: " + row;
      return false;
    }
    records->push_back(r);
    ++expected;
  }
  if (expected == items) return true;
  *error = "the shards' records end at item " + std::to_string(expected) + " of " + std::to_string(items);
  return false;
}

}  // namespace loom::host
