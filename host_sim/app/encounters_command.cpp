// See encounters_command.hpp.
#include "host_sim/app/encounters_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "host_sim/app/encounter_report.hpp"
#include "host_sim/app/shard_run.hpp"
#include "host_sim/flight/flight_plot.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/replay/progress_meter.hpp"

namespace loom::host {
namespace {

struct Settings {
  int n = 0;
  std::uint32_t seed = 1;
  std::string out_dir;
  bool truth_tracks = false;
  bool interim_track_adapter = false;
  int jobs = 2;
  int only = -1;        // fly this encounter alone (its index), -1: all
  bool events = false;  // keep every flight's event log (OUT/events/)
  std::string textures_dir;
  ShardSpec shard;  // the encounters this run flies (docs/closed-loop.md, "Sharding and merging")
};

// The options of `loom_sim encounters` (README.md's command list).
constexpr OptionSpec kOptions[] = {
    int_option("--n", 1, 100000, "encounters", "encounters to fly"),
    int_option("--seed", 0, 4294967295.0, "", "first seed"),
    text_option("--out", "the output folder"),
    // With the truth's tracks the planner never sees the interim adapter's.
    conflicting(flag_option("--truth-tracks", "obstacle tracks from the truth"), "--interim-track-adapter"),
    flag_option("--interim-track-adapter", "the interim track adapter"),
    int_option("--jobs", 1, 256, "jobs", "parallel flights"),
    // One encounter is no set to share out.
    conflicting(int_option("--only", 0, 99999, "", "fly encounter I of the set alone"), "--shard"),
    flag_option("--events", "every flight's event log into OUT/events/"),
    text_option("--data", "the data folder"),
    kShardOption,
};

// 0 when the command line can run, else its status (the reason on stderr).
int read_settings(const CliArgs& args, const char* default_data_dir, Settings* s) {
  const std::string bad = args.check({kOptions});
  if (!bad.empty()) return command_error("encounters", bad, 2);
  s->out_dir = args.get("--out", "");
  if (s->out_dir.empty() || !args.has("--n"))  // --n has no default
    return command_error("encounters", "--n N (1..100000) --seed S --out OUT [--truth-tracks | --interim-track-adapter] "
                                       "[--jobs J]", 2);
  s->n = args.get_int("--n", 0);
  s->seed = static_cast<std::uint32_t>(args.get_double("--seed", 1));
  s->truth_tracks = args.has("--truth-tracks");
  s->interim_track_adapter = args.has("--interim-track-adapter");
  s->jobs = args.get_int("--jobs", 2);
  s->only = args.get_int("--only", -1);
  s->events = args.has("--events");
  if (s->only >= s->n) return command_error("encounters", "--only I needs I < --n N", 2);
  s->textures_dir = textures_dir_of(args, default_data_dir);
  return start_shard_run(args, "encounters", s->out_dir, &s->shard);
}

// Where the planner's moving obstacles come from, for the report.
const char* pipeline_of(const Settings& s) {
  return s.truth_tracks            ? "planner obstacles from truth (--truth-tracks)"
         : s.interim_track_adapter ? "whole pipeline, moving obstacles from the interim track adapter"
                                   : "whole pipeline, moving obstacles from the tracks' states";
}

bool write_csv(const Settings& settings, const std::vector<EncounterRecord>& records, std::string* error) {
  return write_file(settings.out_dir + "/encounters.csv", [&](std::FILE* csv) {
    std::fprintf(csv, "index,geometry,intruders,static_obstacle,policy,end,success,safety_violated,min_separation_m,"
                    "path_overhead,plans,replans,commits,reactive_actions,max_tree_nodes,plan_overruns\n");
    for (const EncounterRecord& rec : records)
      for (int p = 0; p < kEncounterPolicyCount; ++p) {
        const EncounterRun& r = rec.runs[p];
        const FlightResult& f = r.flight;
        std::fprintf(csv, "%d,%s,%d,%d,%s,%s,%d,%d,%.3f,%.4f,%d,%d,%d,%d,%d,%u\n", rec.encounter.index,
                     to_string(rec.encounter.geometry), rec.encounter.intruders, rec.encounter.static_obstacle ? 1 : 0,
                     to_string(kEncounterPolicies[p]), r.ok ? to_string(f.end) : "error", succeeded(r) ? 1 : 0,
                     f.safety_violated ? 1 : 0, r.ok ? f.min_separation_m : 0.0,
                     path_overhead(rec.encounter.scenario, r), f.planner_counters.plans, f.planner_counters.replans,
                     f.planner_counters.commits, f.planner_counters.reactive_actions, f.max_tree_nodes_used,
                     plan_overruns(f));
      }
  }, error);
}

bool write_plots(const Settings& settings, const EncounterRecord& rec, std::string* error) {
  PlotInput in = scenario_plot(rec.encounter.scenario, rec.encounter.scenario.name + " (four policies)");
  for (int p = 0; p < kEncounterPolicyCount; ++p)
    in.trajectories.push_back(flown_trajectory(to_string(kEncounterPolicies[p]), p, rec.runs[p].flight.samples));
  return write_flight_plots(settings.out_dir, "encounter0_", in, error);
}

// OUT/events/encounter_I_POLICY.log: each flight's events, one per line.
bool write_event_logs(const Settings& settings, const std::vector<EncounterRecord>& records, std::string* error) {
  const std::string dir = settings.out_dir + "/events";
  if (!make_folders(dir, error)) return false;
  for (const EncounterRecord& rec : records)
    for (int p = 0; p < kEncounterPolicyCount; ++p) {
      char name[96];
      std::snprintf(name, sizeof name, "/encounter_%d_%s.log", rec.encounter.index, to_string(kEncounterPolicies[p]));
      const std::vector<std::string>& lines = rec.runs[p].flight.events;
      if (!write_file(dir + name, [&](std::FILE* f) {
            for (const std::string& l : lines) std::fprintf(f, "%s\n", l.c_str());
          }, error))
        return false;
    }
  return true;
}

}  // namespace

FlightOptions encounter_flight_options(const Encounter& e, DecisionPolicy policy, bool truth_tracks,
                                       const std::string& textures_dir) {
  FlightOptions o;
  o.textures_dir = textures_dir;
  o.intruder_objects = e.intruder_objects;
  o.static_objects = e.static_objects;
  o.truth_tracks = truth_tracks;
  fw::AppConfig& a = o.app;
  a.decision_policy = policy;
  const bool planner = fw::DetectionApp::uses_planner(policy);
  // The whole pipeline: the planner's moving obstacles come from the
  // motion detector and the tracker (the interim adapter), so those tasks run.
  o.keep_motion = planner && !truth_tracks;
  a.motion_enabled = o.keep_motion;
  // The mission flies at altitude: the navigator's height limits around it.
  a.navigator.min_altitude_m = 1.0f;
  a.navigator.max_altitude_m = 15.0f;
  fw::PlanningConfig& p = a.planning;
  set_planner_vehicle_model(e.scenario, &p);
  p.airspace.min_altitude_m = 1.5f;
  p.airspace.max_altitude_m = 15.0f;
  p.airspace.north_min_m = -20.0f;
  p.airspace.north_max_m = 80.0f;
  p.airspace.east_min_m = -40.0f;
  p.airspace.east_max_m = 40.0f;
  o.safety_radius_m = p.safety.vehicle_radius_m + p.safety.margin_m;
  return o;
}

namespace {


// Flies encounter `index` of (spec, seed) under every policy.
EncounterRecord fly_encounter(const EncounterSpec& spec, std::uint32_t seed, int index, bool truth_tracks,
                              const std::string& textures_dir, bool keep_samples, bool keep_events) {
  EncounterRecord rec;
  rec.encounter = make_encounter(spec, seed, index);
  // The policies fly one world from one start: until their setpoints first
  // differ they fly the same poses and see the same frames, rendered once
  // (docs/closed-loop.md, "Encounters").
  FrameCache frames;
  for (int p = 0; p < kEncounterPolicyCount; ++p) {
    FlightOptions o = encounter_flight_options(rec.encounter, kEncounterPolicies[p], truth_tracks, textures_dir);
    o.frame_cache = &frames;
    if (spec.interim_track_adapter) o.app.planning.obstacles.track_source = TrackObstacleSource::kInterimAdapter;
    o.keep_samples = keep_samples;
    // The plotted encounter's full-decision app shows its memory map (the planner's region).
    if (keep_samples && kEncounterPolicies[p] == DecisionPolicy::kFull) o.memory_map_out = stdout;
    EncounterRun& run = rec.runs[p];
    run.ok = fly_scenario(rec.encounter.scenario, o, &run.flight, &run.error);
    run.flight.fault_ticks = {};  // not reported: a large set's memory
    if (!keep_events) run.flight.events = {};
  }
  return rec;
}

}  // namespace

int run_encounters_command(const CliArgs& args, const char* default_data_dir) {
  Settings settings;
  if (const int status = read_settings(args, default_data_dir, &settings)) return status;
  std::string error;
  // The output folder is proved writable and claimed before the flights (docs/data-formats.md, "Output errors").
  if (!claim_output_folder(settings.out_dir, &error) ||
      !output_path_usable(settings.out_dir + "/encounters.csv", &error) ||
      !flight_plots_usable(settings.out_dir, "encounter0_", &error)) {
    return command_error("encounters", error, 1);
  }
  EncounterSpec spec;
  spec.interim_track_adapter = settings.interim_track_adapter;
  // The set's encounters, or --only's one, or a shard's block of the set.
  const int first = settings.only >= 0 ? settings.only : int(settings.shard.first_of(settings.n));
  const int count = settings.only >= 0 ? 1 : int(settings.shard.owned_of(settings.n));
  std::vector<EncounterRecord> records(static_cast<std::size_t>(count));
  ProgressMeter progress("encounters", "encounters", count);
  const double wall_s = run_jobs(count, settings.jobs, [&](int i) {
    const int index = first + i;  // its draw comes from its index alone
    records[std::size_t(i)] = fly_encounter(spec, settings.seed, index, settings.truth_tracks, settings.textures_dir,
                                            index == (settings.only >= 0 ? settings.only : 0), settings.events);
  }, &progress);
  if (settings.events && !write_event_logs(settings, records, &error)) return command_error("encounters", error, 1);

  EncounterTotals totals;
  for (const EncounterRecord& rec : records)
    add_encounter(rec, encounter_flight_options(rec.encounter, DecisionPolicy::kFull, false, "").safety_radius_m,
                  &totals);
  // The plots are the set's first encounter's (a shard without it has none).
  const bool plotted = !records.empty() && records.front().encounter.index == (settings.only >= 0 ? settings.only : 0);
  if (!write_csv(settings, records, &error) || (plotted && !write_plots(settings, records.front(), &error)))
    return command_error("encounters", error, 1);
  const bool sharded = args.has(kShardOption.name);
  EncounterReportHeader header;
  header.flown = count;
  header.encounters = sharded ? count : settings.n;
  header.seed = settings.seed;
  header.pipeline = pipeline_of(settings);
  header.jobs = settings.jobs;
  header.wall_s = wall_s;
  header.out_dir = settings.out_dir;
  header.note = sharded ? shard_note(settings.shard, settings.n, "encounters") : "";
  print_encounter_report(stdout, header, totals);
  // A shard's totals and manifest last, for merge.
  if ((sharded && !write_encounter_totals(settings.out_dir + "/" + kEncounterTotalsName, totals, &error)) ||
      !finish_shard_run(args, "encounters", settings.out_dir, settings.shard,
                        ShardRunFacts{settings.n, settings.textures_dir, settings.jobs, {wall_s}}, &error))
    return command_error("encounters", error, 1);
  return 0;
}

int merge_encounter_shards(const std::vector<ShardFolder>& shards, const std::string& out_dir) {
  // The run's settings from its options, as the shards read them.
  const StoredCommandLine line("encounters", run_options(shards, out_dir));
  Settings settings;
  if (const int status = read_settings(line.args(), "", &settings)) return status;
  EncounterTotals totals;
  std::string error;
  if (!sum_shard_totals(shards, kEncounterTotalsName, read_encounter_totals, &totals, &error))
    return command_error("merge", error, 1);
  // encounters.csv merged; the plots (the shard with encounter 0) and the event logs copied.
  if (!merge_indexed_csv(shards, "encounters.csv", out_dir, &error) ||
      !copy_unclaimed_files(
          shards, [](const std::string& p) { return p == "encounters.csv" || p == kEncounterTotalsName; }, out_dir,
          &error))
    return command_error("merge", error, 1);
  EncounterReportHeader header;
  header.flown = header.encounters = settings.n;
  header.seed = settings.seed;
  header.pipeline = pipeline_of(settings);
  header.jobs = summed_jobs(shards);
  header.wall_s = longest_wall_s(shards).empty() ? 0.0 : longest_wall_s(shards).front();
  header.out_dir = out_dir;
  header.note = merge_note(shards, "the wall time, the jobs, the plan task's times and overruns, encounters.csv's "
                                   "plan_overruns column");
  print_encounter_report(stdout, header, totals);
  return 0;
}

}  // namespace loom::host
