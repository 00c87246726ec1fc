// The fault campaigns' per-flight records as a shard writes them
// (docs/closed-loop.md, "Sharding and merging"): OUT/shard_records.csv, one
// row per flight, every field the tables are printed from, exactly (a
// double as %.17g). Merged by the CSV merger, read back into the records
// the campaign itself holds, in flight order, so that merge prints the
// table the whole run prints.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "host_sim/flight/fault_campaign.hpp"
#include "host_sim/flight/stacked_campaign.hpp"

namespace loom::host {

inline constexpr const char* kFaultRecordsName = "shard_records.csv";

// Single faults: the first field is the flight's index.
std::string fault_records_csv(const std::vector<FaultFlightRecord>& records);
bool read_fault_record(const std::string& row, FaultFlightRecord* record);

// --stacked: the first field is the flight's work item over the seeds,
// (seed - first_seed) * per_seed + index.
std::string stacked_records_csv(const std::vector<StackedFlightRecord>& records, std::uint32_t first_seed,
                                int per_seed);
bool read_stacked_record(const std::string& row, StackedFlightRecord* record);

// The records of merged rows (a header, then one row per work item, in
// order): false, naming the row, for one that is not a record, or when
// the rows are not every item 0..items-1 once.
bool read_fault_records(const std::string& csv, long long items, std::vector<FaultFlightRecord>* records,
                        std::string* error);
bool read_stacked_records(const std::string& csv, long long items, std::vector<StackedFlightRecord>* records,
                          std::string* error);

}  // namespace loom::host
