// `loom_sim replay`: the firmware app, unmodified, on a recording folder
// through the simulation port (recorded camera, recording autopilot, a
// stepped schedule clock and the host's monotonic clock for task times).
#pragma once
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "algo/expansion/expansion_detector_config.hpp"
#include "algo/motion/motion_detector.hpp"
#include "firmware/app_config.hpp"
#include "firmware/scheduler.hpp"
#include "firmware/state_history.hpp"

namespace loom::host {

struct ReplayOptions {
  // Whose timetable the app runs (firmware/board_profiles.hpp); the
  // development host's by default, a board's to replay as that board would.
  fw::BoardId board = fw::BoardId::kWorkstation;
  std::string recording_dir;
  std::string out_dir;
  // For recordings without timestamps.txt: frame_N at (N - N_first) / rate.
  // With timestamps.txt the nominal rate is that of the median step, unless
  // rate_from_timestamps is off (the budget workload: its sets' exact rate;
  // `loom_sim replay --fps`: the rate the camera was run at, as a record-mode
  // recording's flight used).
  double frame_rate_hz = 30.0;
  bool rate_from_timestamps = true;
  // The telemetry's latency mis-set (s): each state of telemetry.csv is
  // taken as this much older than it is (its time moved back; received
  // times kept), as a companion that over-compensates the link's latency
  // by that much would stamp it. 0: as recorded. docs/sensor-errors.md,
  // "A mis-set latency".
  double telemetry_latency_error_s = 0.0;
  bool write_pictures = true;
  // 0: every frame; N: stop after the first N frames; -1: after the
  // recording's last frame, without the tick that then finds the stream's end.
  int max_frames = 0;
  // Host replays let every task run each tick (see AppConfig::tick_budget_us);
  // 0 replays the flight rule of one camera period per tick.
  std::int64_t tick_budget_us = 10'000'000;
  ExpansionDetectorConfig detector{};
  // The moving-obstacle tasks (motion, track; AppConfig::motion_enabled).
  // Off, their rows stay in the timetable and do nothing; the frontal
  // detector's result (detections.csv) does not depend on them.
  bool motion_enabled = true;
  MotionDetectorConfig motion{};  // the motion task's detector (AppConfig::motion)
  std::FILE* report = stdout;   // memory map, budget report, summary; nullptr for none
  // Each refused frame (a file that next_frame() could not read) is named
  // here with its reason; nullptr for none. Refused frames fail the replay
  // unless skip_bad_frames (`--skip-bad-frames`; docs/data-formats.md).
  std::FILE* errors = stderr;
  bool skip_bad_frames = false;
  // Navigation on under this decision policy, flying this path (its start,
  // then the waypoints); empty: no navigation. The budget workload flies one
  // so that every task of the timetable runs.
  std::vector<NedPoint> mission;
  DecisionPolicy decision_policy = DecisionPolicy::kFull;
  // The vehicle's state set before each tick, at the schedule clock's time
  // (a rendered camera's path); empty: a still vehicle, or telemetry.csv.
  std::function<VehicleState(double t_s)> vehicle_state;
  fw::TaskRunObserver* task_observer = nullptr;  // sees each task run (null: none)
};

struct ReplaySummary {
  int frames = 0;
  int evaluated = 0;
  int obstacle_frames = 0;
  int hover_frames = 0;
  long long first_obstacle_frame = -1;  // the N of frame_N, -1 when none
  int camera_errors = 0;
  int refused_frames = 0;  // frames whose file was refused at replay time (each named on `errors`)
  // Frames missing from the capture index (N of frame_N) between delivered
  // frames, and in how many gaps (AppCounters::frames_lost, capture_gaps).
  int dropped_frames = 0;
  int capture_gaps = 0;
  int pictures = 0;
  std::size_t startup_bytes = 0;
  int track_rows = 0;                 // rows written to OUT/tracks.csv
  double detect_median_ms = 0, detect_p90_ms = 0;              // the frontal detector's task, host timer
  double motion_track_median_ms = 0, motion_track_p90_ms = 0;  // motion detection + tracking tasks
  // The whole per-frame work: the tick that captured, detected, tracked,
  // decided and logged a frame (host timer), and the ticks longer than the
  // camera period (Scheduler::loop_stats).
  double frame_median_ms = 0, frame_p90_ms = 0, frame_max_ms = 0;
  unsigned ticks = 0, tick_overruns = 0;
  // The moving-obstacle tasks (firmware AppCounters, algo/tracking counters).
  int motion_frames = 0;
  int motion_failures = 0;            // frames without a background model
  int coasting_held_back = 0;         // coasting tracks not reported (algo/tracking/track_reporting.hpp)
  unsigned pyramid_reallocations = 0; // LK pyramids that outgrew the motion arena
  unsigned refused_track_births = 0;  // the track table was full
  std::vector<double> motion_track_ms;  // per frame, motion + track task times (host timer)
  // telemetry.csv rows (0 without the file) and the frames per StateStatus
  // of their vehicle state (firmware/state_history.hpp).
  int telemetry_samples = 0;
  int frame_states[fw::kStateStatusCount] = {};
  // The states served by each frame's take time (taken.txt), not by its
  // capture time (hal/sim/taken_times.hpp).
  bool served_by_take_time = false;
};

// False with a reason when the recording or the output cannot be used, when
// an output file could not be written (the reason names it), or when a
// frame was refused and skip_bad_frames is off.
bool run_replay(const ReplayOptions& options, ReplaySummary* summary, std::string* error);

// Why the firmware app refused `config` at init, in the user's terms: the
// detector's own reason when it is the detector (the frame size, the
// region of interest; ExpansionDetector::config_problem), else the app's.
std::string app_refusal(const fw::AppConfig& config, const char* app_error);

}  // namespace loom::host
