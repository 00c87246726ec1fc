// What start-up needs to know: image size, camera rate, the detector's
// parameters and the task budgets. Defaults are for the paper's camera
// at 30 Hz; docs/timing-budget.md explains each budget.
#pragma once
#include <cstdint>

#include "algo/avoidance_navigator.hpp"
#include "algo/expansion_config.hpp"
#include "algo/motion_detector.hpp"
#include "algo/multi_target_tracker.hpp"
#include "algo/track_reporting.hpp"

namespace loom::fw {

struct TaskBudgets {
  std::int64_t capture_us = 4000;   // read one frame into a pool slot
  std::int64_t detect_us = 30000;   // describe, match, measure (SIFT, 640x480 ROI)
  std::int64_t motion_us = 12000;  // corners, LK, homography, B image, clusters (640x480 at 320 px)
  std::int64_t track_us = 1000;    // Kalman tracks, association, the obstacle list
  std::int64_t decide_us = 500;
  std::int64_t log_us = 8000;       // host sinks write CSV rows and pictures
};

struct AppConfig {
  int width_px = 640;
  int height_px = 480;
  double camera_rate_hz = 30.0;
  ExpansionConfig detector{};
  TaskBudgets budgets{};
  // Time one tick may take before later tasks are skipped (ArduPilot's
  // rule). 0: one camera period, as in flight. A replay on a host passes a
  // large value so that every frame is logged; task overruns, tick overruns
  // and load are still counted against the camera period.
  std::int64_t tick_budget_us = 0;
  // A detection older than this means perception has stalled: hover (safe reaction).
  double max_detection_age_s = 0.5;
  // The decision re-sends its command at this rate even when unchanged.
  double command_refresh_hz = 2.0;
  // Closed-loop navigation (issue 3): when enabled, decide flies the loaded
  // mission with algo/avoidance_navigator (velocity setpoints every tick)
  // instead of sending hover/continue commands to an autopilot that flies
  // the mission itself. The camera geometry and the hover limits are filled
  // in from `detector` at init.
  bool navigation_enabled = false;
  NavigatorConfig navigator{};
  // Moving obstacles (issue 4): the motion-detection and tracking tasks.
  // Off: their rows stay in the table and do nothing (and no memory is
  // carved for them).
  bool motion_enabled = true;
  MotionDetectorConfig motion{};
  TrackerConfig tracker{};
  TrackReportingConfig track_reporting{};  // which coasting tracks reach the obstacle list and the sink
};

}  // namespace loom::fw
