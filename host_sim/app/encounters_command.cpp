// See encounters_command.hpp.
#include "host_sim/app/encounters_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "host_sim/replay/progress_meter.hpp"
#include "host_sim/flight/flight_plot.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/scoring/quantile.hpp"

namespace loom::host {
namespace {

constexpr int kEncounterPolicyCount = 4;
constexpr DecisionPolicy kEncounterPolicies[kEncounterPolicyCount] = {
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
bool succeeded(const EncounterRun& r) {
  return r.ok && r.flight.end == FlightEnd::kGoalReached && !r.flight.safety_violated;
}

// Flown length / straight mission length - 1 (0 for a flight that could not start).
double path_overhead(const Scenario& s, const EncounterRun& r) {
  const NedPoint& g = s.waypoints_ned.back();
  const double dx = g.x_m - s.start_ned.x_m, dy = g.y_m - s.start_ned.y_m, dz = g.z_m - s.start_ned.z_m;
  return r.ok ? r.flight.path_length_m / std::sqrt(dx * dx + dy * dy + dz * dz) - 1.0 : 0.0;
}

std::uint32_t plan_overruns(const FlightResult& r) {
  for (const FlightResult::TaskTimes& t : r.tasks)
    if (std::string(t.name) == "plan") return t.stats.overruns;
  return 0;
}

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
    int_option("--only", 0, 99999, "", "fly encounter I of the set alone"),
    flag_option("--events", "every flight's event log into OUT/events/"),
    text_option("--data", "the data folder"),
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
  return 0;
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

double fraction(int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; }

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

// The plan row's budget of the board the flights run (AppConfig::board).
std::int64_t plan_budget_us() {
  const fw::BoardProfile& board = fw::board_profile(fw::AppConfig{}.board);
  return fw::task_row(board.rows, board.row_count, fw::TaskId::kPlan).budget_us;
}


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
  const int first = settings.only >= 0 ? settings.only : 0;
  const int count = settings.only >= 0 ? 1 : settings.n;
  std::vector<EncounterRecord> records(static_cast<std::size_t>(count));
  ProgressMeter progress("encounters", "encounters", count);
  const double wall_s = run_jobs(count, settings.jobs, [&](int i) {
    records[std::size_t(i)] = fly_encounter(spec, settings.seed, first + i, settings.truth_tracks,
                                            settings.textures_dir, i == 0, settings.events);
  }, &progress);
  if (settings.events && !write_event_logs(settings, records, &error)) return command_error("encounters", error, 1);

  // Tallies per geometry and policy; then rows by static obstacle (without,
  // with) and by intruder count (1, 2, 3); "all" last.
  constexpr int kStaticRow = kEncounterGeometryCount, kCountRow = kStaticRow + 2, kAllRow = kCountRow + 3;
  int flown[kAllRow + 1][kEncounterPolicyCount] = {};
  int ok[kAllRow + 1][kEncounterPolicyCount] = {};
  std::vector<double> separation[kEncounterPolicyCount], overhead[kEncounterPolicyCount], plan_ms;
  long plans[kEncounterPolicyCount] = {}, replans[kEncounterPolicyCount] = {}, reactive[kEncounterPolicyCount] = {};
  long overruns = 0, plan_runs = 0;
  int max_nodes = 0, node_capacity = 0, errors = 0;
  for (const EncounterRecord& rec : records) {
    const int g = static_cast<int>(rec.encounter.geometry);
    for (int p = 0; p < kEncounterPolicyCount; ++p) {
      const EncounterRun& r = rec.runs[p];
      if (!r.ok) {
        ++errors;
        continue;
      }
      const FlightResult& f = r.flight;
      const int rows[] = {g, kStaticRow + (rec.encounter.static_obstacle ? 1 : 0),
                          kCountRow + std::clamp(rec.encounter.intruders, 1, 3) - 1, kAllRow};
      for (int row : rows) {
        ++flown[row][p];
        if (succeeded(r)) ++ok[row][p];
      }
      separation[p].push_back(f.min_separation_m);
      if (f.end == FlightEnd::kGoalReached) overhead[p].push_back(path_overhead(rec.encounter.scenario, r));
      plans[p] += f.planner_counters.plans;
      replans[p] += f.planner_counters.replans;
      reactive[p] += f.planner_counters.reactive_actions;
      if (kEncounterPolicies[p] == DecisionPolicy::kFull) {
        plan_ms.insert(plan_ms.end(), f.plan_times_ms.begin(), f.plan_times_ms.end());
        overruns += plan_overruns(f);
        plan_runs += static_cast<long>(f.plan_times_ms.size());
        max_nodes = std::max(max_nodes, f.max_tree_nodes_used);
        node_capacity = std::max(node_capacity, f.tree_node_capacity);
      }
    }
  }
  if (!write_csv(settings, records, &error) || (!records.empty() && !write_plots(settings, records.front(), &error)))
    return command_error("encounters", error, 1);

  std::printf("encounters: %d, seed %u, %s, %d jobs, wall %.1f s, %d flights refused\n", count, settings.seed,
              settings.truth_tracks            ? "planner obstacles from truth (--truth-tracks)"
              : settings.interim_track_adapter ? "whole pipeline, moving obstacles from the interim track adapter"
                                               : "whole pipeline, moving obstacles from the tracks' states",
              settings.jobs, wall_s, errors);
  std::printf("\nsuccess (goal in time, no collision, safety zone %.2f m kept against the true intruders)\n",
              encounter_flight_options(records.front().encounter, DecisionPolicy::kFull, false, "").safety_radius_m);
  std::printf("%-18s %6s", "encounters", "flown");
  for (DecisionPolicy p : kEncounterPolicies) std::printf(" %15s", to_string(p));
  std::printf("\n");
  const char* const kExtraRows[] = {"no_static_obstacle", "static_obstacle", "1_intruder", "2_intruders",
                                    "3_intruders", "all"};
  for (int g = 0; g <= kAllRow; ++g) {
    const char* name = g < kEncounterGeometryCount ? to_string(static_cast<EncounterGeometry>(g))
                                                   : kExtraRows[g - kEncounterGeometryCount];
    std::printf("%-18s %6d", name, flown[g][0]);
    for (int p = 0; p < kEncounterPolicyCount; ++p) std::printf(" %15.3f", fraction(ok[g][p], flown[g][p]));
    std::printf("\n");
  }
  std::printf("\n%-16s %12s %12s %12s %12s %10s %10s %10s\n", "policy", "min_sep_p5_m", "min_sep_p50_m",
              "overhead_p50", "overhead_p90", "plans", "replans", "react_steps");
  for (int p = 0; p < kEncounterPolicyCount; ++p) {
    const bool any = !separation[p].empty();
    const bool any_overhead = !overhead[p].empty();
    std::printf("%-16s %12.2f %12.2f %12.3f %12.3f %10ld %10ld %10ld\n", to_string(kEncounterPolicies[p]),
                any ? quantile_of(separation[p], 0.05) : 0.0, any ? quantile_of(separation[p], 0.5) : 0.0,
                any_overhead ? quantile_of(overhead[p], 0.5) : 0.0, any_overhead ? quantile_of(overhead[p], 0.9) : 0.0,
                plans[p], replans[p], reactive[p]);
  }
  const double p50 = plan_ms.empty() ? 0.0 : quantile_of(plan_ms, 0.5);
  const double p99 = plan_ms.empty() ? 0.0 : quantile_of(plan_ms, 0.99);
  const double pmax = plan_ms.empty() ? 0.0 : quantile_of(plan_ms, 1.0);
  std::printf("\nplan task (full decision, host timer): %ld runs, p50 %.3f ms, p99 %.3f ms, max %.3f ms, "
              "%ld overruns of its %lld us budget; tree nodes used at most %d of %d\n",
              plan_runs, p50, p99, pmax, overruns, static_cast<long long>(plan_budget_us()),
              max_nodes, node_capacity);
  std::printf("files: %s/encounters.csv, %s/encounter0_top.svg, %s/encounter0_side.svg\n", settings.out_dir.c_str(),
              settings.out_dir.c_str(), settings.out_dir.c_str());
  const int all = kAllRow;
  std::printf("encounters=%d success=%.3f straight=%.3f reactive_only=%.3f free_zone_only=%.3f plan_p50_ms=%.3f "
              "plan_p99_ms=%.3f\n",
              settings.n, fraction(ok[all][3], flown[all][3]), fraction(ok[all][0], flown[all][0]),
              fraction(ok[all][1], flown[all][1]), fraction(ok[all][2], flown[all][2]), p50, p99);
  return 0;
}

}  // namespace loom::host
