// The stacked fault campaign (`loom_sim fault-campaign --stacked`,
// docs/faults.md, "Stacked faults"): the fault campaign's short flights
// (fault_campaign.hpp) with two or three faults injected at once. For every
// unordered pair of the injected kinds and for a few named triples, N
// flights; the order of the faults is drawn, the first onset in [1, 3] s,
// each later one within the window every earlier one is still on (so that
// they overlap), each duration as in the single-fault campaign. Each flight
// is judged by judge_stacked_flight (stacked_judge.hpp). One control flight
// without a fault per seed. Host tool (std::vector, std::string, threads).
#pragma once
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "host_sim/flight/fault_injection.hpp"
#include "host_sim/flight/stacked_judge.hpp"

namespace loom::host {

struct StackedGroup {
  std::string name;                 // "camera_stall+nan_state"
  std::vector<InjectedFault> kinds;  // 2 or 3
  bool triple() const { return kinds.size() == 3; }
};
// Every unordered pair of the kInjectedFaultCount kinds (in kind order),
// then the named triples (docs/faults.md, "Stacked faults").
const std::vector<StackedGroup>& stacked_groups();

struct StackedCampaignSettings {
  int flights_per_group = 17;
  std::uint32_t seed = 1;  // the first seed
  int seeds = 1;           // seed, seed + 1, ...: flown one after another
  int jobs = 2;
  std::string textures_dir;                 // "" = procedural textures
  std::function<void()> on_flight_done;     // progress (called from the workers), may be empty
  // Indices into stacked_groups() to fly (the tests' short runs); empty: all.
  std::vector<int> only_groups;
  // The flights this run flies, by seed and index in it (a shard's,
  // docs/closed-loop.md, "Sharding and merging"); empty: every flight.
  std::function<bool(std::uint32_t seed, int index)> flies;
};

struct StackedFlightRecord {
  std::uint32_t seed = 0;
  int index = 0;          // the flight's index in its seed
  int group = -1;         // in stacked_groups(); -1: the control flight
  std::vector<FaultInjection> injections;
  bool flew = false;      // fly_scenario ran (false: it could not start; error says why)
  std::string error;
  StackedVerdict verdict;
  std::uint32_t raised = 0;        // every fault raised in the flight (bits)
  std::uint32_t other_faults = 0;  // ... besides the injected ones' own, for the log
  double wall_s = 0.0;
  bool control() const { return group < 0; }
  // Flew and was safe within bound (the control flight: nothing raised, no collision).
  bool pass() const;
};

// The injections of flight `index` of `group`, drawn from the seed.
std::vector<FaultInjection> draw_stacked_injections(const StackedGroup& group, int index, std::uint32_t seed,
                                                    double period_s, const fw::AppConfig& app);
// " "-separated, in the --fault syntax: "camera_stall@1.234:0.800 nan_state@...".
std::string describe_injections(const std::vector<FaultInjection>& injections);

// A seed's flights: flights_per_group per group flown and the control flight (the last).
int stacked_flights_per_seed(const StackedCampaignSettings& settings);
// Flies one seed: flights_per_group per group and the control flight (those
// settings.flies takes), appended to `records` in order. Answers the wall time.
double run_stacked_campaign_seed(const StackedCampaignSettings& settings, std::uint32_t seed,
                                 std::vector<StackedFlightRecord>* records);

struct StackedSeedRun {
  std::uint32_t seed = 0;
  double wall_s = 0.0;
};
// The table per group over every seed, a line per seed, the worst seed,
// pair and triple, the failed flights (their injections in the --fault
// syntax) and the result line; true when every flight passed.
bool print_stacked_campaign(const StackedCampaignSettings& settings, const std::vector<StackedFlightRecord>& records,
                            const std::vector<StackedSeedRun>& seeds, std::FILE* out);
bool write_stacked_campaign_csv(const std::string& path, const std::vector<StackedFlightRecord>& records,
                                std::string* error);

}  // namespace loom::host
