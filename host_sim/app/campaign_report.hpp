// The campaign's tables (`loom_sim campaign`, docs/closed-loop.md): what
// the flights add up to (CampaignTotals) and the summary printed from it.
// The totals are sums, maxima and a bag of detection distances (sorted
// before their quantiles), so a sharded run's totals add up to the whole
// run's (docs/closed-loop.md, "Sharding and merging"): add_totals, and the
// file a shard writes them to (written and read back bit for bit).
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "host_sim/flight/flight.hpp"
#include "host_sim/flight/scenario.hpp"

namespace loom::host {

// A shard's totals, in its folder beside its CSVs.
inline constexpr const char* kCampaignTotalsName = "shard_totals.txt";

struct ClassTally {
  int situated = 0, detected = 0;
};

// The flight plotted per environment (Figs. 17-18: the first straight
// flight with a trajectory): its index (-1: none yet) and scenario name.
struct PlottedFlight {
  int flight = -1;
  std::string name;
};

// What the tables are made of, over the flights that flew.
struct CampaignTotals {
  ClassTally tally[2][6][2];  // environment (indoor, outdoor), class, approaching
  ClassTally bare[2];         // untextured walls and pillars, per environment
  int flights_ok = 0, successes = 0, straight_ok = 0, straight_success = 0, hover_ok = 0, hover_success = 0;
  int frames = 0, false_alarm_frames = 0, errors = 0, not_encountered = 0;
  std::vector<double> distances;               // textured obstacles detected, m
  std::vector<FlightResult::TaskTimes> tasks;  // host timer: summed runs and times, largest max
  double render_s = 0.0, app_s = 0.0;          // host wall time
  PlottedFlight plotted[2];                    // indoor, outdoor
};

// One flight's figures, then its obstacles' (the test obstacles tallied).
void add_flight(const FlightResult& r, bool hover, CampaignTotals* totals);
void add_obstacle(const ObstacleOutcome& o, bool indoor, bool approaching, CampaignTotals* totals);
// Another run's (a shard's) totals into these; the plotted flights are the
// lower-numbered of the two.
void add_totals(const CampaignTotals& from, CampaignTotals* into);

// Tables 1 and 3, the untextured obstacles, the detection distances, the
// firmware task table, then `note` (when not empty: what a shard or a merge
// is, and whose host timings these are), the totals line and the
// `detection_accuracy=...` line last. `flights`: the flights run.
void print_campaign_summary(std::FILE* out, int flights, int jobs, const CampaignTotals& totals, double wall_s,
                            const std::string& note);

bool write_campaign_totals(const std::string& path, const CampaignTotals& totals, std::string* error);
// False, naming the file and the line, for a file that is not whole totals.
bool read_campaign_totals(const std::string& path, CampaignTotals* totals, std::string* error);

}  // namespace loom::host
