// The encounters' tables (`loom_sim encounters`, docs/closed-loop.md,
// "Encounters"): what the four policies' flights add up to
// (EncounterTotals) and the report printed from it. The totals are counts,
// sums, maxima and bags of values (sorted before their quantiles), so a
// sharded run's totals add up to the whole run's (docs/closed-loop.md,
// "Sharding and merging"); a shard writes them to a file, read back bit
// for bit.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "algo/planning/decision.hpp"
#include "host_sim/flight/encounter.hpp"
#include "host_sim/flight/flight.hpp"

namespace loom::host {

// A shard's totals, in its folder beside encounters.csv.
inline constexpr const char* kEncounterTotalsName = "shard_totals.txt";

inline constexpr int kEncounterPolicyCount = 4;
inline constexpr DecisionPolicy kEncounterPolicies[kEncounterPolicyCount] = {
    DecisionPolicy::kStraight, DecisionPolicy::kReactiveOnly, DecisionPolicy::kFreeZoneOnly, DecisionPolicy::kFull};

// One policy's flight of one encounter.
struct EncounterRun {
  bool ok = false;  // flown (false: start-up refused, see error)
  std::string error;
  FlightResult flight;  // its samples kept for the plotted encounter only
};

struct EncounterRecord {
  Encounter encounter;
  EncounterRun runs[kEncounterPolicyCount];
};

// Goal reached in time, no collision, the safety zone kept.
bool succeeded(const EncounterRun& r);
// Flown length / straight mission length - 1 (0 for a flight that could not start).
double path_overhead(const Scenario& s, const EncounterRun& r);
// The plan task's runs over its budget by the host timer.
std::uint32_t plan_overruns(const FlightResult& r);

// Rows: the geometries, then without / with a static obstacle, then 1, 2
// and 3 intruders, then all.
inline constexpr int kEncounterStaticRow = kEncounterGeometryCount;
inline constexpr int kEncounterCountRow = kEncounterStaticRow + 2;
inline constexpr int kEncounterAllRow = kEncounterCountRow + 3;
inline constexpr int kEncounterRows = kEncounterAllRow + 1;

struct EncounterTotals {
  int flown[kEncounterRows][kEncounterPolicyCount] = {};
  int ok[kEncounterRows][kEncounterPolicyCount] = {};
  std::vector<double> separation[kEncounterPolicyCount], overhead[kEncounterPolicyCount];
  long long plans[kEncounterPolicyCount] = {}, replans[kEncounterPolicyCount] = {},
            reactive[kEncounterPolicyCount] = {};
  // The full decision's plan task (host timer) and tree.
  std::vector<double> plan_ms;
  long long overruns = 0, plan_runs = 0;
  int max_nodes = 0, node_capacity = 0, errors = 0;
  // The safety radius of the lowest-numbered encounter added (-1: none yet).
  int first_encounter = -1;
  double safety_radius_m = 0.0;
};

void add_encounter(const EncounterRecord& rec, double safety_radius_m, EncounterTotals* totals);
// Another run's (a shard's) totals into these.
void add_totals(const EncounterTotals& from, EncounterTotals* into);

// What the report says of the run besides its totals.
struct EncounterReportHeader {
  int flown = 0;       // encounters flown (the first line)
  int encounters = 0;  // the set's size (the last line)
  std::uint32_t seed = 1;
  const char* pipeline = "";  // where the planner's obstacles come from
  int jobs = 1;
  double wall_s = 0.0;
  std::string out_dir;
  std::string note;  // a shard's or a merge's line, "" none
};
void print_encounter_report(std::FILE* out, const EncounterReportHeader& header, const EncounterTotals& totals);

bool write_encounter_totals(const std::string& path, const EncounterTotals& totals, std::string* error);
// False, naming the file and the line, for a file that is not whole totals.
bool read_encounter_totals(const std::string& path, EncounterTotals* totals, std::string* error);

}  // namespace loom::host
