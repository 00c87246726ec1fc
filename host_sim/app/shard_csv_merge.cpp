// See shard_csv_merge.hpp.
#include "host_sim/app/shard_csv_merge.hpp"

#include <algorithm>

#include "host_sim/app/shard_values.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/scoring/csv_fields.hpp"

namespace loom::host {
namespace {

struct Row {
  long long item = 0;
  std::string text;  // without its newline
};

std::size_t field_count(const std::string& line) { return std::size_t(std::count(line.begin(), line.end(), ',')) + 1; }

// The part's rows (after its header) into *rows. Its header must be
// *header, or becomes it when *header is empty (the first part's).
bool read_part(const CsvShardPart& part, const std::string& first_path, long long items, const CsvRowItem& item_of,
               std::string* header, std::vector<Row>* rows, std::string* error) {
  std::string text;
  if (!read_text_file(part.path, &text, error)) return false;
  if (text.empty()) return fail(error, part.path + ": empty (no header; truncated?)");
  if (text.back() != '\n') return fail(error, part.path + ": its last line is not ended (truncated)");
  std::size_t start = 0;
  int line = 0;
  long long previous = -1;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    std::string row = text.substr(start, end - start);
    start = end + 1;
    const std::string where = part.path + ":" + std::to_string(++line) + ": ";
    if (line == 1) {
      if (header->empty()) *header = row;
      if (row != *header)
        return fail(error, part.path + ": its header is not " + first_path + "'s (another command or version)");
      continue;
    }
    Row r;
    if (row.empty()) return fail(error, where + "an empty row");
    if (field_count(row) < field_count(*header))
      return fail(error, where + std::to_string(field_count(row)) + " fields, the header has " +
                             std::to_string(field_count(*header)) + " (truncated or not this file's row)");
    if (!item_of(row, &r.item) || r.item < 0 || r.item >= items)
      return fail(error, where + "no work item of the run (0 to " + std::to_string(items - 1) + ") in the row");
    if (!part.shard.owns(r.item, items))
      return fail(error, where + "item " + std::to_string(r.item) + " is not shard " + part.shard.text() + "'s");
    if (r.item < previous) return fail(error, where + "item " + std::to_string(r.item) + " after item " +
                                                  std::to_string(previous) + " (rows out of order)");
    previous = r.item;
    r.text = std::move(row);
    rows->push_back(std::move(r));
  }
  return true;
}

}  // namespace

bool first_field_item(const std::string& row, long long* item) { return read_integer(row.substr(0, row.find(',')), item); }

bool merge_shard_csv_text(const std::vector<CsvShardPart>& parts, long long items, const CsvRowItem& item_of,
                          std::string* merged, std::string* error) {
  if (parts.empty()) return fail(error, "no shard files to merge");
  std::vector<Row> rows;
  std::string first_header;
  for (const CsvShardPart& part : parts)
    if (!read_part(part, parts.front().path, items, item_of, &first_header, &rows, error)) return false;
  // Items are disjoint between shards: a stable sort keeps each item's rows in its shard's order.
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.item < b.item; });
  merged->assign(first_header + "\n");
  for (const Row& r : rows) merged->append(r.text + "\n");
  return true;
}

bool merge_shard_csvs(const std::vector<CsvShardPart>& parts, long long items, const CsvRowItem& item_of,
                      const std::string& out_path, std::string* error) {
  std::string merged;
  return merge_shard_csv_text(parts, items, item_of, &merged, error) && write_text_file(out_path, merged, error);
}

}  // namespace loom::host
