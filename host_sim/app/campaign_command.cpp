// See campaign_command.hpp.
#include "host_sim/app/campaign_command.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "host_sim/app/campaign_report.hpp"
#include "host_sim/app/fly_command.hpp"
#include "host_sim/app/shard_run.hpp"
#include "host_sim/flight/campaign.hpp"
#include "host_sim/flight/flight.hpp"
#include "host_sim/flight/flight_plot.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/replay/progress_meter.hpp"

namespace loom::host {
namespace {

struct FlightRecord {
  int flight = 0;  // its index in the campaign: its seed and its world
  bool ok = false;
  std::string error;
  Scenario scenario;
  FlightResult result;
};

struct CampaignSettings {
  int flights = 0;
  std::uint32_t seed = 0;
  std::string out_dir;
  int jobs = 1;
  double fps_hz = kCampaignCameraRate_hz;
  ShardSpec shard;  // the flights this run flies (docs/closed-loop.md, "Sharding and merging")
};

// The options of `loom_sim campaign` (README.md's command list).
constexpr OptionSpec kCampaignOptions[] = {
    int_option("--flights", 1, 100000, "flights", "flights in the campaign"),
    int_option("--seed", 0, 4294967295.0, "", "campaign seed"),
    text_option("--out", "the output folder"),
    int_option("--jobs", 1, 256, "jobs", "parallel flights"),
    text_option("--policy", "straight, reactive_only, free_zone_only or full"),
    real_option("--fps", 5, 60, "Hz", "camera frame rate"),
    text_option("--data", "the data folder"),
    flag_option("--exact-telemetry", "diagnostics: the firmware is told the true state, no sensor errors"),
    flag_option("--no-vehicle-state", "the frontal detector ignores the vehicle state (its image-only rules)"),
    // It prints one scenario and flies nothing: the flights' options would be ignored.
    conflicting(int_option("--print-flight", 0, 99999, "", "index of the flight whose scenario is printed"),
                "--flights --out --jobs --policy --data --shard"),
    kShardOption,
};

// 0 when the command line can run, else its status (the reason on stderr).
int read_settings(const CliArgs& args, CampaignSettings* settings) {
  const std::string bad = args.check({kCampaignOptions});
  if (!bad.empty()) return command_error("campaign", bad, 2);
  settings->flights = args.get_int("--flights", 200);
  settings->seed = static_cast<std::uint32_t>(args.get_double("--seed", 1));
  settings->out_dir = args.get("--out", "");
  settings->jobs = args.get_int("--jobs", 2);
  settings->fps_hz = args.get_double("--fps", kCampaignCameraRate_hz);
  if (settings->out_dir.empty() && !args.has("--print-flight"))
    return command_error("campaign", "--flights N (1..100000) --seed S --out OUT [--jobs J] are required", 2);
  DecisionPolicy parsed{};
  if (!parse_decision_policy(args.get("--policy", "free_zone_only").c_str(), &parsed))
    return command_error("campaign", "--policy takes straight, reactive_only, free_zone_only or full", 2);
  return start_shard_run(args, "campaign", settings->out_dir, &settings->shard);
}

FlightOptions campaign_flight_options(const CliArgs& args, const std::string& default_data_dir) {
  FlightOptions options;
  options.textures_dir = textures_dir_of(args, default_data_dir);
  options.keep_samples = true;
  // --policy: which branches of the one decision module fly
  // (algo/planning/decision.hpp); the default is the app's.
  if (args.has("--policy")) parse_decision_policy(args.get("--policy", "").c_str(), &options.app.decision_policy);
  // The sensor errors are on unless a diagnosis turns them off (docs/sensor-errors.md).
  if (args.has("--exact-telemetry")) options.sensor_errors = exact_telemetry();
  if (args.has("--no-vehicle-state")) options.app.detector.use_vehicle_state = false;
  return options;
}

// Flies the flights of this run's shard (all without --shard), `jobs` at a
// time, in flight order; answers the wall time taken.
double fly_all(const CampaignSettings& settings, const FlightOptions& options, std::vector<FlightRecord>* records) {
  records->assign(std::size_t(settings.shard.owned_of(settings.flights)), FlightRecord{});
  ProgressMeter progress("campaign", "flights", long(records->size()));
  return run_jobs(int(records->size()), settings.jobs, [&](int k) {
    FlightRecord& rec = (*records)[std::size_t(k)];
    // The k-th flight of shard K/N's block; its seed and world come from its index alone.
    const int i = int(settings.shard.first_of(settings.flights)) + k;
    rec.flight = i;
    const std::string text = campaign_flight_text(i, settings.seed, settings.fps_hz);
    if (!parse_scenario(text, settings.seed + std::uint32_t(i), &rec.scenario, &rec.error)) return;
    FlightOptions flight = options;
    set_planner_for_scenario(rec.scenario, &flight.app);
    rec.ok = fly_scenario(rec.scenario, flight, &rec.result, &rec.error);
    if (i >= 12) rec.result.samples.clear();  // keep the trajectories of the plotted flights only
  }, &progress);
}

// The flight's obstacles.csv rows, and its test obstacles in the tallies.
void add_obstacles(int i, const Scenario& sc, const FlightResult& r, std::FILE* ocsv, CampaignTotals* totals) {
  const bool indoor = sc.world.environment.kind == EnvironmentKind::kIndoor;
  for (const ObstacleOutcome& o : r.obstacles) {
    const SceneObject& obj = sc.world.objects[std::size_t(o.object_index)];
    const bool approaching = obj.velocity_mps.x != 0.0 || obj.velocity_mps.y != 0.0;
    std::fprintf(ocsv, "%d,%d,%s,%s,%s,%d,%d,%d,%d,%.3f,%d\n", i, o.object_index, to_string(o.obstacle_class),
                 indoor ? "indoor" : "outdoor", approaching ? "approaching" : "static", o.untextured ? 1 : 0,
                 o.test_obstacle ? 1 : 0, o.encountered ? 1 : 0, o.detected ? 1 : 0, o.detection_distance_m,
                 o.hit ? 1 : 0);
    add_obstacle(o, indoor, approaching, totals);
  }
}

// Figs. 17-18: the first straight flight's trajectory per environment (of
// those with one: the first 12 keep theirs), and its scenario. Indoor is
// colour 0, outdoor 1, whichever comes first, so that a shard draws its
// plot as the whole run would. False with the failed file named in *error.
bool plot_first_straight_flight(const std::string& out_dir, int i, const Scenario& sc, const FlightResult& r,
                                CampaignTotals* totals, std::string* error) {
  const int env = sc.world.environment.kind == EnvironmentKind::kIndoor ? 0 : 1;
  if (r.samples.empty() || sc.kind == ScenarioKind::kHover || totals->plotted[env].flight >= 0) return true;
  totals->plotted[env] = PlottedFlight{i, sc.name};
  PlotInput fig = scenario_plot(sc, "campaign flight " + sc.name);
  fig.trajectories.push_back(flown_trajectory(sc.name, env, r.samples));
  return write_flight_plots(out_dir, env == 0 ? "indoor_" : "outdoor_", fig, error) &&
         write_text_file(out_dir + "/flights/" + sc.name + ".scn", describe(sc), error);
}

// Per-flight and per-obstacle records (flights.csv, obstacles.csv), the
// totals and the plots; false with the file named in *error.
bool write_records(const std::string& out_dir, const std::vector<FlightRecord>& records, CampaignTotals* totals,
                   std::string* error) {
  // Every write and close is checked; the error names the file (docs/data-formats.md, "Output errors").
  OutputFile flights_csv, obstacles_csv;
  if (!flights_csv.open(out_dir + "/flights.csv", error) || !obstacles_csv.open(out_dir + "/obstacles.csv", error))
    return false;
  std::FILE* fcsv = flights_csv.get();
  std::FILE* ocsv = obstacles_csv.get();
  std::fprintf(fcsv, "flight,name,kind,environment,success,end,duration_s,frames,false_alarm_frames,obstacles\n");
  std::fprintf(ocsv, "flight,object,class,environment,motion,untextured,test,encountered,detected,detection_distance_m,hit\n");
  for (const FlightRecord& rec : records) {
    const int i = rec.flight;
    if (!rec.ok) {
      ++totals->errors;
      std::fprintf(stderr, "flight %d: %s\n", i, rec.error.c_str());
      continue;
    }
    const Scenario& sc = rec.scenario;
    const FlightResult& r = rec.result;
    const bool indoor = sc.world.environment.kind == EnvironmentKind::kIndoor;
    add_flight(r, sc.kind == ScenarioKind::kHover, totals);
    std::fprintf(fcsv, "%d,%s,%s,%s,%d,%s,%.2f,%d,%d,%zu\n", i, sc.name.c_str(), to_string(sc.kind),
                 indoor ? "indoor" : "outdoor", r.success ? 1 : 0, to_string(r.end), r.duration_s, r.frames,
                 r.false_alarm_frames, sc.world.objects.size());
    add_obstacles(i, sc, r, ocsv, totals);
    if (!plot_first_straight_flight(out_dir, i, sc, r, totals, error)) return false;
  }
  return flights_csv.close(error) && obstacles_csv.close(error);
}

}  // namespace

int run_campaign_command(const CliArgs& args, const std::string& default_data_dir) {
  CampaignSettings settings;
  if (const int status = read_settings(args, &settings)) return status;
  if (args.has("--print-flight")) {  // the scenario text of one flight, for `loom_sim fly`
    std::fputs(campaign_flight_text(args.get_int("--print-flight", 0), settings.seed, settings.fps_hz).c_str(), stdout);
    return 0;
  }
  // The output folders are proved writable before the flights, not after them.
  std::string error;
  if (!claim_output_folder(settings.out_dir, &error) || !prepare_output_folder(settings.out_dir + "/flights", &error) ||
      !output_path_usable(settings.out_dir + "/flights.csv", &error) ||
      !output_path_usable(settings.out_dir + "/obstacles.csv", &error) ||
      !output_path_usable(settings.out_dir + "/summary.txt", &error)) {
    return command_error("campaign", error, 1);
  }
  const FlightOptions options = campaign_flight_options(args, default_data_dir);
  std::vector<FlightRecord> records;
  const double wall = fly_all(settings, options, &records);
  CampaignTotals totals;
  const bool sharded = args.has(kShardOption.name);
  const int flown = int(records.size());
  const std::string note = sharded ? shard_note(settings.shard, settings.flights, "flights") : "";
  // Table 1, Table 3 and the rest, on stdout and in summary.txt; a shard's
  // totals and manifest last, for merge.
  if (!write_records(settings.out_dir, records, &totals, &error) ||
      !print_report(settings.out_dir + "/summary.txt",
                    [&](std::FILE* out) { print_campaign_summary(out, flown, settings.jobs, totals, wall, note); },
                    &error) ||
      (sharded && !write_campaign_totals(settings.out_dir + "/" + kCampaignTotalsName, totals, &error)) ||
      !finish_shard_run(args, "campaign", settings.out_dir, settings.shard,
                        ShardRunFacts{settings.flights, options.textures_dir, settings.jobs, {wall}}, &error))
    return command_error("campaign", error, 1);
  return totals.errors == 0 ? 0 : 1;
}

}  // namespace loom::host
