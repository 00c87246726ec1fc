// loom_sim: the host tools over the firmware app and the simulation port;
// the commands and their options: usage() below, README.md's command list.
#include <cstdio>
#include <cstring>
#include <string>

#include <opencv2/core.hpp>

#include "host_sim/app/approach_command.hpp"
#include "host_sim/app/bench.hpp"
#include "core/edit_distance.hpp"
#include "host_sim/app/budget_check_command.hpp"
#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/detector_options.hpp"
#include "host_sim/app/encounters_command.hpp"
#include "host_sim/app/fault_campaign_command.hpp"
#include "host_sim/app/frontal_eval_command.hpp"
#include "host_sim/app/intruders_command.hpp"
#include "host_sim/app/main_options.hpp"
#include "host_sim/app/merge_command.hpp"
#include "host_sim/app/motion_eval_command.hpp"
#include "host_sim/app/sitl_command.hpp"
#include "host_sim/app/state_eval_command.hpp"
#include "host_sim/app/campaign_command.hpp"
#include "host_sim/app/fly_command.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/replay/replay.hpp"

#ifndef LOOM_SCENARIO_DIR
#define LOOM_SCENARIO_DIR "host_sim/scenarios"
#endif
#ifndef LOOM_BUDGETS_DIR
#define LOOM_BUDGETS_DIR "host_sim/budgets"
#endif
#ifndef LOOM_DEFAULT_DATA_DIR
#define LOOM_DEFAULT_DATA_DIR ""
#endif

namespace {

using loom::host::command_error;

void usage() {
  std::printf(
      "usage:\n"
      "  loom_sim [--out DIR]              demo: a closed-loop flight around an obstacle, with its plots\n"
      "  loom_sim detect-demo              render a synthetic approach, replay it, report the detection\n"
      "  loom_sim replay --recording DIR --out OUT [--fps HZ] [--no-pictures] [--skip-bad-frames]\n"
      "                  a refused frame (truncated, trailing bytes, not a regular file) is named on stderr\n"
      "                  and fails the replay, unless --skip-bad-frames (docs/data-formats.md)\n"
      "  loom_sim approach --out DIR [--width PX --height PX --fps HZ --speed MPS --start M --end M\n"
      "                    --motion approach|recede|static|lateral|yaw --texture NAME --noise SIGMA --seed N]\n"
      "  loom_sim bench [--data DIR] [--frames N]\n"
      "  loom_sim budget-check [--profile pi4,pi5] [--frames N (12)] [--baseline FILE] [--update-baseline]\n"
      "                        [--gate budget|baseline (budget)] [--valgrind PATH (/usr/bin/valgrind)] [--jobs J (1)]\n"
      "                        instructions per task run under callgrind for each board's camera and timetable,\n"
      "                        OpenCV at its SSE2 baseline; exit 1 when a task is over its budget or a frame over\n"
      "                        the board's (with --gate baseline: only where the baseline was not), or >5%% above\n"
      "                        the baseline\n"
      "                        (docs/timing-budget.md)\n"
      "  loom_sim intruders --out DIR [--sequences N --frames-per-sequence K --seed S --width PX --height PX\n"
      "                     --static]   moving-object sequences with truth boxes (default 24 x 90, 320x240)\n"
      "  loom_sim motion-eval --recording DIR --out OUT   score OUT/tracks.csv against DIR/truth.csv\n"
      "  loom_sim campaign --flights N --seed S --out OUT [--jobs J] [--policy straight|reactive_only|free_zone_only|full]\n"
      "                    [--exact-telemetry]   (diagnostics: no sensor errors, docs/sensor-errors.md)\n"
      "  loom_sim encounters --n N --seed S --out OUT [--truth-tracks] [--jobs J]   moving intruders, four\n"
      "                      policies compared (docs/closed-loop.md, \"Encounters\")\n"
      "  campaign, encounters, fault-campaign, frontal-eval [--shard K/N]   only the K-th of N blocks of the work\n"
      "                      items, into a new or empty --out; then\n"
      "  loom_sim merge --out DIR SHARD_DIR...   the whole run's output from its N shards (docs/closed-loop.md,\n"
      "                      \"Sharding and merging\")\n"
      "  loom_sim fly --scenario FILE --out OUT [--seed S] [--textures DIR] [--quiet] [--policy straight|reactive_only|free_zone_only|full]\n"
      "               [--fault KIND@T[:DURATION]]...   faults injected at T s of simulated time (docs/faults.md)\n"
      "  loom_sim fault-campaign --injections N --seed S [--jobs J] [--out DIR]   every fault kind N times,\n"
      "                          its safe state checked against its bound (docs/faults.md)\n"
      "  loom_sim frontal-eval --out OUT [--seeds N (5) --seed S (1) --clips-per-kind K (6) --width PX (320)\n"
      "                        --height PX --fps HZ (30) --jobs J (2) --keep-frames --with-motion]   the frontal\n"
      "                        detector on rendered approach, passing and non-approach clips\n"
      "                        (docs/frontal-validation.md)\n"
      "  loom_sim state-eval --out OUT [--seeds N (5) --seed S (1) --sequences K (12) --frames F (90)\n"
      "                      --class drone|person|generic --no-expansion-cue --camera-speed-mps V]   obstacle states\n"
      "                      (range, velocity) against the intruder scenes' truth, by distance (docs/obstacle-state.md)\n"
      "  loom_sim sitl --autopilot px4|ardupilot --scenario FILE [--out DIR (loom-sitl)] [--flight-binary PATH]\n"
      "                [--no-flight-binary] [--link-port N (14540)] [--frames-socket PATH] [--link-loss-at S\n"
      "                --link-loss-for S] [--seed S] [--policy straight|reactive_only|free_zone_only|full]\n"
      "                [--timeout-s S (the scenario's)]\n"
      "                a simulated PX4 / ArduPilot over UDP MAVLink; loom_flight flies the scenario's mission\n"
      "                through its PX4 / ArduPilot driver, frames served on a Unix socket (docs/sitl.md)\n"
      "detector options (replay, demo, frontal-eval): --paper --feature sift|orb|brisk|akaze --interval-frames N\n"
      "  --interval-s S --ttc-threshold-s S --relative-ttc-threshold-s S (0: off) --no-in-path --noise-sigmas Z --ratio R\n"
      "  --area-threshold A --size-threshold S --camera-fov-diag-deg D (diagonal field of view of the camera)\n"
      "data: --data DIR (default %s)\n",
      LOOM_DEFAULT_DATA_DIR);
}

// The demo: one closed-loop flight around a person-sized panel
// (host_sim/scenarios/demo.scn), its records and plots in --out (default
// ./loom-demo-flight).
int run_flight_demo(const loom::host::CliArgs& args) {
  const std::string bad = args.check({loom::host::kDemoOptions});
  if (!bad.empty()) return command_error("", bad, 2);
  const std::string scenario = std::string(LOOM_SCENARIO_DIR) + "/demo.scn";
  const std::string out = args.get("--out", "loom-demo-flight");
  std::string seed = args.get("--seed", "1");
  std::string words[] = {"loom_sim", "fly", "--scenario", scenario, "--out", out, "--seed", seed};
  char* argv[sizeof words / sizeof words[0]];
  for (std::size_t i = 0; i < sizeof words / sizeof words[0]; ++i) argv[i] = words[i].data();
  const loom::host::CliArgs fly_args(static_cast<int>(sizeof argv / sizeof argv[0]), argv, 2);
  std::printf("demo: the firmware app flies %s in closed loop (renderer, vehicle model, autopilot link)\n",
              scenario.c_str());
  const int rc = loom::host::run_fly_command(fly_args, LOOM_DEFAULT_DATA_DIR);
  if (rc == 0 || rc == 3)
    std::printf("plots: %s/top.svg %s/front.svg %s/side.svg; trajectory %s/trajectory.csv; events %s/events.log\n",
                out.c_str(), out.c_str(), out.c_str(), out.c_str(), out.c_str());
  return rc;
}

int run_replay_command(const loom::host::CliArgs& args) {
  const std::string bad = args.check({loom::host::kReplayOptions, loom::host::kDetectorOptions});
  if (!bad.empty()) return command_error("replay", bad, 2);
  loom::host::ReplayOptions options;
  options.recording_dir = args.get("--recording", "");
  options.out_dir = args.get("--out", "");
  if (options.recording_dir.empty() || options.out_dir.empty())
    return command_error("replay", "--recording DIR and --out OUT are required", 2);
  options.frame_rate_hz = args.get_double("--fps", options.frame_rate_hz);
  // A rate given is the camera's nominal rate, timestamps or not.
  if (args.has("--fps")) options.rate_from_timestamps = false;
  options.write_pictures = !args.has("--no-pictures");
  options.skip_bad_frames = args.has("--skip-bad-frames");
  std::string error;
  if (!(options.frame_rate_hz > 0) ||
      !loom::host::detector_config_from_args(args, &options.detector, &error)) {
    return command_error("replay", error.empty() ? "--fps needs a positive number" : error, 2);
  }
  // The output folder is this run's until it exits (docs/data-formats.md, "Output errors").
  if (!loom::host::claim_output_folder(options.out_dir, &error)) return command_error("replay", error, 1);
  loom::host::ReplaySummary summary;
  if (!loom::host::run_replay(options, &summary, &error)) return command_error("replay", error, 1);
  return 0;
}

int run_bench_command(const loom::host::CliArgs& args) {
  const std::string bad = args.check({loom::host::kBenchOptions});
  if (!bad.empty()) return command_error("bench", bad, 2);
  loom::host::BenchOptions options;
  options.data_dir = args.get("--data", LOOM_DEFAULT_DATA_DIR);
  options.synthetic_frames = args.get_int("--frames", options.synthetic_frames);
  return loom::host::run_bench(options);
}

}  // namespace

int main(int argc, char** argv) {
  // One OpenCV thread, as in flight (the firmware app sets it too); the
  // benchmark calls the detector directly and must time the same thing.
  cv::setNumThreads(0);
  const char* command = argc >= 2 && std::strncmp(argv[1], "--", 2) != 0 ? argv[1] : "";
  const int first = command[0] != '\0' ? 2 : 1;
  const loom::host::CliArgs args(argc, argv, first);
  if (args.has("--help") || args.has("-h")) {
    usage();
    return 0;
  }
  if (std::strcmp(command, "") == 0) return run_flight_demo(args);
  // One table: the dispatch and the "did you mean" hint read the same names.
  using loom::host::CliArgs;
  struct Command {
    const char* name;
    int (*run)(const CliArgs& args);
  };
  static const Command kCommands[] = {
      {"detect-demo", [](const CliArgs& a) { return loom::host::run_demo(a, LOOM_DEFAULT_DATA_DIR); }},
      {"replay", run_replay_command},
      {"approach", [](const CliArgs& a) { return loom::host::run_approach_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"campaign", [](const CliArgs& a) { return loom::host::run_campaign_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"encounters", [](const CliArgs& a) { return loom::host::run_encounters_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"fault-campaign",
       [](const CliArgs& a) { return loom::host::run_fault_campaign_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"fly", [](const CliArgs& a) { return loom::host::run_fly_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"intruders", [](const CliArgs& a) { return loom::host::run_intruders_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"frontal-eval",
       [](const CliArgs& a) { return loom::host::run_frontal_eval_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"motion-eval", [](const CliArgs& a) { return loom::host::run_motion_eval_command(a); }},
      {"sitl", [](const CliArgs& a) { return loom::host::run_sitl_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"state-eval", [](const CliArgs& a) { return loom::host::run_state_eval_command(a, LOOM_DEFAULT_DATA_DIR); }},
      {"budget-check", [](const CliArgs& a) { return loom::host::run_budget_check_command(a, LOOM_BUDGETS_DIR); }},
      {"merge", loom::host::run_merge_command},
      {"bench", run_bench_command},
  };
  for (const Command& c : kCommands)
    if (std::strcmp(command, c.name) == 0) return c.run(args);
  // The nearest command's name, when it is close (a typo), as for options.
  const char* nearest = nullptr;
  int nearest_distance = 3;  // at most two edits away
  for (const Command& c : kCommands) {
    const int d = loom::edit_distance(command, c.name);
    if (d < nearest_distance) nearest = c.name, nearest_distance = d;
  }
  if (nearest != nullptr) {
    std::fprintf(stderr, "loom_sim: unknown command '%s' (did you mean %s?)\n", command, nearest);
  } else {
    std::fprintf(stderr, "loom_sim: unknown command '%s'; loom_sim --help lists the commands\n", command);
  }
  return 2;
}
