// See fly_command.hpp.
#include "host_sim/telemetry/telemetry_writer.hpp"
#include "host_sim/app/fly_command.hpp"

#include <cerrno>
#include <cstdio>

#include "algo/planning/decision.hpp"
#include "host_sim/flight/flight.hpp"
#include "host_sim/flight/flight_plot.hpp"
#include "host_sim/replay/output_files.hpp"

namespace loom::host {

void print_task_times(const std::vector<FlightResult::TaskTimes>& tasks, std::FILE* out, int runs_width) {
  std::fprintf(out, "%-10s %*s %10s %10s %10s %9s\n", "task", runs_width, "runs", "mean_us", "max_us", "budget_us",
               "overruns");
  for (const FlightResult::TaskTimes& t : tasks)
    std::fprintf(out, "%-10s %*u %10lld %10lld %10lld %9u\n", t.name, runs_width, t.stats.runs,
                 static_cast<long long>(t.stats.mean_time_us()), static_cast<long long>(t.stats.max_time_us),
                 static_cast<long long>(t.budget_us), t.stats.overruns);
}

bool flight_records_usable(const std::string& out_dir, const std::string& plot_prefix, std::string* error) {
  for (const char* name : {"trajectory.csv", "events.log", "budget.txt", "scenario.scn", "telemetry.csv"})
    if (!output_path_usable(out_dir + "/" + name, error)) return false;
  return flight_plots_usable(out_dir, plot_prefix, error);
}

bool write_flight_records(const std::string& out_dir, const Scenario& scenario, const FlightResult& result,
                          std::string* error) {
  // Every write and close is checked; the error names the file (docs/data-formats.md, "Output errors").
  if (!prepare_output_folder(out_dir, error)) return false;
  const auto trajectory = [&](std::FILE* f) {
    std::fprintf(f, "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad,phase,obstacle,nearest_object,"
                    "nearest_distance_m,keypoints,kept,ttc_s,margin,ratio_c,relative_ratio_c,trigger\n");
    for (const FlightSample& s : result.samples)
      std::fprintf(f, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%s,%d,%d,%.3f,%d,%d,%.3f,%.3f,%.4f,%.4f,%s\n",
                   s.t_s, s.position_ned_m[0], s.position_ned_m[1], s.position_ned_m[2], s.velocity_ned_mps[0],
                   s.velocity_ned_mps[1], s.velocity_ned_mps[2], s.roll_rad, s.pitch_rad, s.yaw_rad,
                   to_string(s.phase), s.obstacle ? 1 : 0, s.nearest_object, s.nearest_distance_m, s.keypoints,
                   s.kept, s.ttc_s, s.margin, s.ratio_c, s.relative_ratio_c, to_string(s.trigger));
  };
  const auto events = [&](std::FILE* f) {
    for (const std::string& line : result.events) std::fprintf(f, "%s\n", line.c_str());
    std::fprintf(f, "end=%s success=%d duration_s=%.2f frames=%d false_alarm_frames=%d\n", to_string(result.end),
                 result.success ? 1 : 0, result.duration_s, result.frames, result.false_alarm_frames);
    std::fprintf(f, "%s\n", fault_summary(result.app_counters, result.autopilot_failsafes).c_str());
  };
  if (!write_file(out_dir + "/trajectory.csv", trajectory, error) || !write_file(out_dir + "/events.log", events, error) ||
      !write_file(out_dir + "/budget.txt", [&](std::FILE* f) { print_task_times(result.tasks, f); }, error) ||
      !write_text_file(out_dir + "/scenario.scn", describe(scenario), error) ||
      (!result.telemetry.empty() && !write_telemetry_csv(out_dir + "/telemetry.csv", result.telemetry, error)))
    return false;
  PlotInput plot = scenario_plot(scenario, scenario.name + " (" + to_string(result.end) + ")");
  plot.trajectories.push_back(flown_trajectory(scenario.name, 0, result.samples));
  return write_flight_plots(out_dir, "", plot, error);
}

int run_fly_command(const CliArgs& args, const std::string& default_data_dir) {
  // README.md's command list.
  static constexpr OptionSpec kOptions[] = {
      text_option("--scenario", "the scenario file"),
      text_option("--out", "the output folder"),
      int_option("--seed", 0, 4294967295.0, "", "scenario seed"),
      // --data serves only to find DATA/textures here.
      conflicting(text_option("--textures", "the textures folder"), "--data"),
      text_option("--data", "the data folder (its textures)"),
      flag_option("--quiet", "no event log on stdout"),
      text_option("--policy", "straight, reactive_only, free_zone_only or full"),
      repeatable(text_option("--fault", "KIND@T[:DURATION], repeatable: a fault injected at T s (docs/faults.md)")),
  };
  const std::string bad = args.check({kOptions});
  if (!bad.empty()) return command_error("fly", bad, 2);
  const std::string scenario_path = args.get("--scenario", "");
  const std::string out_dir = args.get("--out", "");
  if (scenario_path.empty() || out_dir.empty())
    return command_error("fly", "--scenario FILE and --out OUT are required", 2);
  const auto seed = static_cast<std::uint32_t>(args.get_double("--seed", 1.0));  // its range: kOptions
  Scenario scenario;
  std::string error;
  if (!load_scenario_file(scenario_path, seed, &scenario, &error))
    return command_error("fly", error, 2);
  FlightOptions options;
  options.textures_dir = textures_dir_of(args, default_data_dir);
  options.event_log = args.has("--quiet") ? nullptr : stdout;
  for (const std::string& text : args.get_all("--fault")) {
    FaultInjection injection;
    if (!parse_fault_injection(text, &injection, &error)) return command_error("fly", error, 2);
    options.faults.push_back(injection);
  }
  // --policy: which branches of the one decision module fly (algo/planning/decision.hpp).
  if (args.has("--policy")) {
    if (!parse_decision_policy(args.get("--policy", "").c_str(), &options.app.decision_policy))
      return command_error("fly", "--policy takes straight, reactive_only, free_zone_only or full", 2);
    set_planner_for_scenario(scenario, &options.app);
    // The planner's moving obstacles come from the motion and track tasks,
    // as on board (loom_flight's motion=1): they run with it.
    options.keep_motion = fw::DetectionApp::uses_planner(options.app.decision_policy);
    options.app.motion_enabled = options.keep_motion;
  }
  // The output folder is proved writable and claimed, and every record's
  // name checked, before the flight, not after it.
  if (!claim_output_folder(out_dir, &error) || !flight_records_usable(out_dir, "", &error))
    return command_error("fly", error, 1);
  FlightResult result;
  if (!fly_scenario(scenario, options, &result, &error)) return command_error("fly", error, 1);
  if (!write_flight_records(out_dir, scenario, result, &error)) return command_error("fly", error, 1);
  print_task_times(result.tasks, stdout);
  std::printf("%s\n", fault_summary(result.app_counters, result.autopilot_failsafes).c_str());
  const double sim_fps = result.frames / std::max(1e-9, result.render_wall_s + result.app_wall_s);
  std::printf("RESULT: %s, %s after %.1f s (%d frames, %.0f simulated frames/s); records in %s\n",
              result.success ? "success" : "failure", to_string(result.end), result.duration_s, result.frames,
              sim_fps, out_dir.c_str());
  return result.success ? 0 : 3;
}

}  // namespace loom::host
