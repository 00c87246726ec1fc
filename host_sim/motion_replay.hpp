// Host harness for issue 4, part 1: replays a recording folder (frame_N.pgm,
// optional timestamps.txt; hal/sim RecordedCamera) through the moving-object
// detector (algo/motion_detector.hpp) and the multi-target tracker
// (algo/multi_target_tracker.hpp), and writes OUT/tracks.csv for
// ../shared/tools/score_tracks.py and host_sim/track_score.hpp:
//   frame,track_id,x,y,w,h,vx,vy,state
// frame is the N of frame_N; boxes in pixels, top-left origin, in the
// recording's own resolution; vx, vy the track's centre velocity (px/s);
// state "confirmed" (updated this frame) or "coasting" (predicted; written
// only while the B image still shows change under the prediction and the
// prediction is still certain enough, see algo/track_reporting.hpp:
// coasting rows need motion under them and a certain prediction). The tracker reports confirmed tracks only,
// so no tentative rows are written.
// Optionally OUT/detections.csv (frame,x,y,w,h,vx,vy,points,score) and
// OUT/motion_frames.csv (one row per frame: status and diagnostics).
//
// `upscale` = 2 replays every frame at twice the size (bilinear) and maps
// the boxes back, to time and check the module at 640 x 480 on a 320 x 240
// recording. Timing (steady clock, per frame, detection and tracking) is
// measured here, never in algo/. Host tool: std::vector and files are fine.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "algo/motion_detector.hpp"
#include "algo/multi_target_tracker.hpp"
#include "algo/track_reporting.hpp"

namespace loom::sim {

struct MotionReplayConfig {
  MotionDetectorConfig detector{};
  TrackerConfig tracker{};
  double frame_rate_hz = 30.0;  // when the folder has no timestamps.txt
  int max_frames = 0;           // 0: all
  int upscale = 1;              // 1 or 2
  bool write_detections = false;
  bool write_frame_log = false;
  // Sets glibc's mmap and trim thresholds (mallopt, process-wide) before the
  // replay so that the scratch OpenCV allocates inside GFTT and LK every
  // frame (up to a few hundred KB, above glibc's 128 KB mmap threshold) is
  // recycled from the heap instead of being mapped, page-faulted and
  // unmapped each frame: 13 ms -> 7.5 ms a frame at 640 x 480 on the
  // development host. The firmware application should do the same at
  // start-up (or give OpenCV a pool); see docs/moving-obstacles.md.
  bool keep_freed_memory = true;
  // Which coasting tracks are written (algo/track_reporting.hpp).
  TrackReportingConfig reporting{};
  int picture_frame = -1;  // when >= 0: OUT/b_<N>.pgm, B_{t-1} at that frame N (for inspection)
};

struct MotionReplayResult {
  int frames = 0;
  int width_px = 0, height_px = 0;  // as processed (after upscaling)
  int status_counts[16] = {};        // by MotionFrameStatus
  int detections = 0;
  int track_rows = 0;
  int hidden_coasting_rows = 0;  // coasting rows not written (coast_* rules)
  std::uint32_t pyramid_reallocations = 0;
  std::vector<double> detect_ms, track_ms, total_ms;  // per processed frame, wall clock
  // Per frame, detection and tracking, on this thread's CPU clock: on a
  // shared machine the wall clock also counts time the thread was not running.
  std::vector<double> cpu_ms;
  double median_detect_ms = 0, median_track_ms = 0, median_total_ms = 0, p95_total_ms = 0, median_cpu_ms = 0;
  TrackerCounters tracker{};
  std::string tracks_csv;  // OUT/tracks.csv
};

// False (with *error) when the folder cannot be opened, the output cannot be
// written or the detector cannot be initialised for the frame size.
bool run_motion_replay(const std::string& recording_dir, const std::string& out_dir, const MotionReplayConfig& config,
                       MotionReplayResult* result, std::string* error);

// "frames=400 640x480 detect_ms=5.1 track_ms=0.02 total_ms=5.2 p95_ms=6.0 ..." (no newline).
std::string motion_replay_summary(const MotionReplayResult& result);

}  // namespace loom::sim
