// What start-up needs to know: image size, camera rate, the board and each
// method's parameters. Defaults are for the paper's camera at 30 Hz. The
// task budgets are in the board's timetable (firmware/board_profiles.hpp).
#pragma once
#include <cstdint>

#include "algo/avoidance/avoidance_navigator.hpp"
#include "algo/common/camera_roi.hpp"
#include "algo/expansion/expansion_detector_config.hpp"
#include "algo/planning/decision.hpp"
#include "algo/planning/execution_loop.hpp"
#include "algo/planning/static_obstacle_memory.hpp"
#include "firmware/board_profiles.hpp"
#include "firmware/fault_monitor.hpp"
#include "algo/planning/planning_obstacles.hpp"
#include "algo/motion/motion_detector.hpp"
#include "algo/tracking/multi_target_tracker.hpp"
#include "algo/tracking/track_reporting.hpp"

namespace loom::fw {

// The plan task (docs/planning.md, section 9): the execution loop of seed
// 001 III.3 and its obstacles' adapters.
struct PlanningConfig {
  // The closed-loop model the planner simulates (VehicleModel::make at init).
  VehicleLimits limits{};
  GuidanceConfig guidance{};
  float model_step_s = 0.1f;
  ClRrtConfig rrt{};
  ExecutionConfig execution{};  // edge_budget_per_plan is set at init from the plan row's budget
  SafetyConfig safety{};
  Airspace airspace{};
  PlanningObstacleConfig obstacles{};
  // How long a frontal obstacle stays in the planner's world after the
  // detector last flagged it (algo/planning/static_obstacle_memory.hpp).
  StaticObstacleMemoryConfig still_obstacles{};
  // One edge simulation with its constraint check and TreeExpand's
  // bookkeeping (us). 0 (the default): the board's figure
  // (BoardProfile::plan_edge_cost_us); set to override it, e.g. with a
  // target's own measurement (docs/timing-budget.md).
  float edge_cost_us = 0.0f;
  // The share of the plan task's budget TreeExpand may spend (the rest:
  // line 2's prediction, the check of line 11, the adapters).
  float tree_budget_fraction = 0.8f;
};

struct AppConfig {
  // Whose timetable the loop runs (firmware/board_profiles.hpp): the
  // development host's by default, loom_flight's `board` key on a board.
  BoardId board = BoardId::kWorkstation;
  int width_px = 640;
  int height_px = 480;
  double camera_rate_hz = 30.0;
  ExpansionDetectorConfig detector{};
  // The camera's calibrated intrinsics for the navigator and the obstacle
  // states; fx_px == 0 (the default): square pixels and the centre, from
  // detector.camera_fov_diag_deg (intrinsics_from_diagonal_fov).
  PinholeIntrinsics camera_intrinsics{};
  // How the camera sits on the body (core/camera_model.hpp); all zero: looking
  // along the body's x axis. The frames' camera states follow from it.
  CameraMount camera_mount{};
  // Time one tick may take before later tasks are skipped (ArduPilot's
  // rule). 0: one camera period, as in flight. A replay on a host passes a
  // large value so that every frame is logged; task overruns, tick overruns
  // and load are still counted against the camera period.
  std::int64_t tick_budget_us = 0;
  // A detection older than this means perception has stalled: hover (safe reaction).
  double max_detection_age_s = 0.5;
  // The fault state machine's confirm and clear times, the frame and state
  // checks and the hand-over's time (firmware/fault_monitor.hpp, docs/faults.md).
  FaultMonitorConfig faults{};
  // The decision re-sends its command at this rate even when unchanged.
  double command_refresh_hz = 2.0;
  // Closed-loop navigation: when enabled, decide flies the loaded
  // mission with algo/avoidance/avoidance_navigator (velocity setpoints every tick)
  // instead of sending hover/continue commands to an autopilot that flies
  // the mission itself. The camera geometry and the hover limits are filled
  // in from `detector` at init.
  bool navigation_enabled = false;
  AvoidanceNavigatorConfig navigator{};
  // With navigation: which branches of the decision (algo/planning/decision.hpp)
  // may fly. kFreeZoneOnly is seed 000's navigator alone (the behaviour
  // before the planner); the plan task runs for kReactiveOnly and kFull.
  DecisionPolicy decision_policy = DecisionPolicy::kFreeZoneOnly;
  PlanningConfig planning{};
  // Moving obstacles: the motion-detection and tracking tasks.
  // Off: their rows stay in the table and do nothing (and no memory is
  // carved for them).
  bool motion_enabled = true;
  MotionDetectorConfig motion{};
  MultiTargetTrackerConfig tracker{};
  TrackReportingConfig track_reporting{};  // which coasting tracks reach the obstacle list and the sink
};

// The alarm time's vehicle is the planner's (one vehicle: its braking and
// its size; algo/expansion/alarm_time.hpp): what start-up gives the
// frontal detector and what frontal-eval scores against.
inline AlarmTimeConfig vehicle_alarm_config(const AppConfig& config) {
  AlarmTimeConfig a = config.detector.alarm;
  a.brake_decel_mps2 = config.planning.limits.max_accel_mps2;
  a.vehicle_radius_m = config.planning.safety.vehicle_radius_m;
  a.safety_zone_m = config.planning.safety.margin_m;
  return a;
}

}  // namespace loom::fw
