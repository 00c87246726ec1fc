// The fault campaign (`loom_sim fault-campaign`, docs/faults.md,
// "Campaign"): short, cheap closed-loop flights (160x120 at 15 Hz, an
// empty textured room, a straight path at 2 m/s), each with one fault
// injected at an onset and for a duration drawn from the seed; per flight,
// whether the fault's safe state (safe_state_reached) was reached within
// its bound (injection_bound_s), the time it took, whether the fault
// cleared after the injection ended, and whether the flight ran to its
// end without a collision. One control flight without a fault checks that
// nothing is raised. Host tool (std::vector, threads).
#pragma once
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "host_sim/flight/fault_injection.hpp"
#include "host_sim/flight/flight.hpp"

namespace loom::host {

class SeededRandom;

// The campaign flight (shared with the stacked campaign, stacked_campaign.hpp):
// the camera rate, how long a flight goes on after its last injection ends
// (the slowest clear, link, state, brake: 1.0 s, and a margin), the range
// of the onsets (after the detector's first pairs and the navigator's
// take-off) and the app configuration (the firmware's defaults).
inline constexpr double kFaultCampaignFps_hz = 15.0;
inline constexpr double kFaultCampaignAfterInjection_s = 1.5;
inline constexpr double kFaultCampaignMinOnset_s = 1.0;
inline constexpr double kFaultCampaignMaxOnset_s = 3.0;
fw::AppConfig fault_campaign_app();
// An injection's duration: its bound plus 0.1 to 1.0 s (plus
// handover_after_s for the hand-over kinds, so that it is due at times);
// a dropped burst 2P to 1.0 s.
double draw_fault_duration(InjectedFault kind, SeededRandom* random, double period_s, const fw::AppConfig& app);

struct FaultCampaignSettings {
  int injections_per_kind = 50;
  std::uint32_t seed = 1;
  int jobs = 2;
  std::string textures_dir;  // "" = procedural textures
  // The flights this run flies, by index (a shard's, docs/closed-loop.md,
  // "Sharding and merging"); empty: every flight.
  std::function<bool(int flight)> flies;
};

struct FaultFlightRecord {
  int flight = 0;             // its index in the campaign: its draw and its seed
  bool control = false;       // the flight without a fault
  FaultInjection injection;
  bool flew = false;          // fly_scenario ran (false: it could not start; error says why)
  std::string error;
  bool reached = false;       // the safe state within the bound
  double time_to_safe_s = -1; // from the onset to the first tick in the safe state; -1: never
  double bound_s = 0.0;
  bool recovered = false;     // the expected fault was cleared by the end of the flight
  // Kinds whose reaction is the hand-over (docs/faults.md, "Hand-over"):
  // whether the injection lasted long enough that it was due (1), short
  // enough that it must not happen (0), or either (-1); when it came.
  int handover_due = -1;
  double handover_s = -1;     // from the onset to the first tick handed over; -1: never
  double handover_bound_s = 0.0;
  bool handover_ok = true;    // due: within its bound; not due: not at all
  bool collision = false;
  std::uint32_t other_faults = 0;  // faults raised besides the expected one (bits), for the log
  double wall_s = 0.0;
};

// The scenario text of one campaign flight lasting timeout_s.
std::string fault_campaign_scenario_text(double timeout_s);
// One flight of a fault campaign (single or stacked): the campaign's flight
// with these faults injected, its timeout kFaultCampaignAfterInjection_s
// past the last one's end (a control flight's past the latest onset), the
// firmware's defaults, only injected overruns (the table does not depend on
// the host's load). False with a reason when it could not fly.
bool fly_fault_flight(const std::vector<FaultInjection>& faults, std::uint32_t scenario_seed,
                      const std::string& textures_dir, FlightResult* result, std::string* error);
// The injection of flight `index` (kind index % kInjectedFaultCount), drawn from the seed.
FaultInjection draw_fault_injection(int index, std::uint32_t seed, double period_s, const fw::AppConfig& app);
// Judges one flown flight (FlightResult::fault_ticks) against its injection.
void judge_fault_flight(const FlightResult& result, const fw::AppConfig& app, double period_s,
                        FaultFlightRecord* record);

// The campaign's flights: N per kind and the control flight (the last).
int fault_campaign_flights(const FaultCampaignSettings& settings);
// Flies the campaign's flights (those settings.flies takes); records in
// flight order. Answers the wall time.
double run_fault_campaign(const FaultCampaignSettings& settings, std::vector<FaultFlightRecord>* records);
// The table per kind; true when every injection reached its safe state in
// time, no flight failed to fly or collided, and the control flight raised nothing.
bool print_fault_campaign(const FaultCampaignSettings& settings, const std::vector<FaultFlightRecord>& records,
                          double wall_s, std::FILE* out);
bool write_fault_campaign_csv(const std::string& path, const std::vector<FaultFlightRecord>& records,
                              std::string* error);

}  // namespace loom::host
