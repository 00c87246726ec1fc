// The flight module's application: start-up (memory pools sized once from
// the configuration, then sealed), the timetable (firmware/task_table.hpp)
// and one cooperative tick. The only place that chains the tasks: replay,
// the closed-loop flights and the tests drive it through the HAL.
//
//   camera -> [capture] -> FrameRecord (slot, vehicle state at capture)
//          -> [detect]  -> + ExpansionResult (seed 000)
//          -> [motion]  -> + MotionDetections (seed 001 III.1)
//          -> [track]   -> + TrackReports, obstacle states -> ObstacleList
//   [plan]:   with a planning policy, the execution loop of seed 001 III.3
//             (firmware/plan_stage.hpp; its obstacles from
//             algo/planning/planning_obstacles) (10 Hz)
//   [decide]: the fault watch's step (firmware/fault_watch.hpp), hover /
//             continue commands, or with navigation on the one decision
//             (algo/planning/decision.hpp) over the navigator's and the
//             planner's setpoints
//   [log]:    the frame's record to the DetectionSink; the slot is freed
// Each task moves the current frame's record one stage on
// (firmware/frame_record.hpp) and asks the record, not a flag, whether it
// has work; the tasks are in app_perception.cpp and app_decision.cpp.
//
// Safe reactions: an obstacle (or the hover condition) commands hover; a
// detection older than max_detection_age_s (perception stalled: camera
// errors, detector overruns) commands hover too; a full frame pool drops
// the newest frame (counted). The ObstacleList (frontal obstacle and
// tracks) is built every frame for the sink and the tests; the decision's
// priority table is docs/architecture.md, "Decision".
#pragma once
#include <cstdint>
#include <cstdio>
#include <optional>

#include "algo/expansion/expansion_detector.hpp"
#include "firmware/app_config.hpp"
#include "firmware/detection_sink.hpp"
#include "firmware/fault_watch.hpp"
#include "firmware/frame_record.hpp"
#include "firmware/memory_pools.hpp"
#include "firmware/plan_stage.hpp"
#include "firmware/pool_mat_allocator.hpp"
#include "firmware/scheduler.hpp"
#include "firmware/state_history.hpp"
#include "firmware/board_profiles.hpp"
#include "firmware/task_table.hpp"
#include "hal/autopilot.hpp"
#include "hal/camera.hpp"
#include "hal/clock.hpp"

namespace loom::fw {

struct AppCounters {
  std::uint32_t frames_captured = 0;
  std::uint32_t frames_evaluated = 0;  // the detector compared two frames
  std::uint32_t camera_errors = 0;     // kError from the camera (frame lost, stream goes on)
  std::uint32_t frames_dropped_busy = 0;  // no free slot: the newest frame is dropped
  // From the camera's capture index (CameraFrame::capture_index), whatever
  // the port: frames the sensor captured that never reached capture (lost in
  // the driver, the link or the recording; a camera kError in between is
  // counted here too). A gap is counted, never acted on: the detector works
  // on the frames' times.
  std::uint32_t frames_lost = 0;
  std::uint32_t capture_gaps = 0;           // jumps of the index by more than one
  std::uint32_t capture_index_resets = 0;   // the index went back or stood still (driver restart): not a loss
  std::uint32_t stale_hovers = 0;      // hover because perception stalled
  std::uint32_t obstacle_frames = 0;
  std::uint32_t hover_frames = 0;
  std::uint32_t commands_sent = 0;
  std::uint32_t commands_refused = 0;  // the autopilot link refused a command
  std::uint32_t invalid_states = 0;    // no usable vehicle state (NaN, link down)
  std::uint32_t motion_frames = 0;     // frames the motion detector processed
  std::uint32_t motion_failures = 0;   // of those, no background model (too few corners / inliers)
  std::uint32_t coasting_held_back = 0;  // coasting tracks not reported (track_reporting)
  std::uint32_t setpoints_sent = 0;    // closed-loop navigation
  std::uint32_t setpoints_refused = 0;
  std::uint32_t plan_runs = 0;           // execution-loop steps (plan task)
  std::uint32_t plan_invalid_states = 0; // plan task runs without a usable state (skipped)
  std::uint32_t decisions[kDecisionSourceCount] = {};  // decide steps per DecisionSource (hover .. mission)
  // Frames refused before the detector: dark, saturated or garbled
  // (firmware/frame_health.hpp). Repeated frames are still detected on.
  std::uint32_t unusable_frames = 0;
  std::uint32_t fault_onsets[kFaultKindCount] = {};    // per FaultKind (firmware/fault_monitor.hpp)
  std::uint32_t fault_reaction_steps[kFaultReactionCount] = {};  // decide steps per FaultReaction in force (none .. hand-over)
  std::uint32_t handovers = 0;         // hal::VehicleCommand::kHandOver sent (one per episode)
  std::uint32_t states_taken = 0;      // vehicle states into the history (read_new_states)
  std::uint32_t frame_states[kStateStatusCount] = {};  // frames per StateStatus of their state (ok .. invalid)
};

class DetectionApp {
 public:
  DetectionApp(const hal::Clock& schedule_clock, const hal::Clock& duration_timer)
      : schedule_clock_(schedule_clock), scheduler_(schedule_clock, duration_timer) {}
  DetectionApp(const DetectionApp&) = delete;
  DetectionApp& operator=(const DetectionApp&) = delete;

  // Sizes and carves every pool, creates the detector, checks the task
  // table, seals. `observer` (nullable) sees the detector's OpenCV calls.
  // Returns false with a message in error() when anything is refused.
  bool init(const AppConfig& config, hal::Camera* camera, hal::Autopilot* autopilot, DetectionSink* sink,
            ForeignCallObserver* observer = nullptr);

  // Closed-loop navigation (AppConfig::navigation_enabled): the mission to
  // fly. Call after init(), before the first tick; false when refused
  // (navigation off, too many waypoints, non-finite points).
  bool load_path(const NedPoint& start, const NedPoint* waypoints, int count);
  bool load_hover(const NedPoint& point, double duration_s);
  const AvoidanceNavigator& navigator() const { return navigator_; }
  // The plan task (AppConfig::decision_policy kReactiveOnly or kFull): the
  // execution loop, in the region "planner" carved at init; null otherwise.
  const ExecutionLoop* planner() const { return plan_.loop(); }
  const ExecutionOutput& plan_output() const { return plan_.output(); }  // the last run's (held when a run had no state)
  Span<const PredictedObstacle> plan_obstacles() const { return plan_.obstacles(); }
  const Decision& last_decision() const { return last_decision_; }
  const StaticObstacleMemory& still_obstacles() const { return plan_.still_obstacles(); }
  // Replaces the interim track adapter as the planner's source of moving
  // obstacles (the simulator's truth); null: the adapter. Not owned.
  void set_obstacle_source(PlanningObstacleSource* source) { plan_.set_obstacle_source(source); }
  bool planning_active() const { return plan_.active(); }
  // The decision layer's list: the frontal obstacle and the tracks.
  const ObstacleList& obstacles() const { return obstacles_; }
  // What the last decide step saw: the vehicle state (valid false when the
  // autopilot had none) and whether perception was stale (no detection for
  // max_detection_age_s). OBSTACLE_DISTANCE is built from these.
  const VehicleState& decided_state() const { return decided_state_; }
  bool perception_stale() const { return perception_stale_; }
  // The tracks reported this frame (algo/tracking/track_reporting.hpp); all_tracks()
  // includes the coasting ones held back.
  const TrackReports& tracks() const { return reported_tracks_; }
  const TrackReports& all_tracks() const { return tracks_; }
  const MultiTargetTracker& tracker() const { return tracker_; }
  // The tracks' world-frame states of the last track step (state estimator on).
  const ObstacleStateReports& obstacle_states() const { return obstacle_states_; }
  const MotionDetector& motion_detector() const { return motion_; }

  // The fault state machine (docs/faults.md): its faults, their onsets and
  // the reaction in force; what its last step raised and cleared; the
  // statistics of the last frame detect took; the setpoint the last decide
  // step sent (navigation on), the reaction applied.
  const FaultMonitor& fault_monitor() const { return fault_watch_.monitor(); }
  const FaultStep& last_fault_step() const { return fault_watch_.last_step(); }
  const FrameStats& last_frame_stats() const { return fault_watch_.last_frame_stats(); }
  const hal::VelocitySetpoint& last_setpoint() const { return last_setpoint_; }
  // The vehicle's state at the capture time of the frame detect took last,
  // and the rotation since the frame before (firmware/state_history.hpp);
  // the history it comes from.
  const FrameState& frame_state() const { return current_.state; }
  // The frame going down the timetable (firmware/frame_record.hpp).
  const FrameRecord& current_frame() const { return current_; }
  const StateHistory& state_history() const { return state_history_; }
  // Fault injection (the simulation, the tests): takes up to `count` free
  // frame slots out of the pool, as a sink that keeps frames would; capture
  // then finds none (counted in FramePool::exhausted_count()). Answers how
  // many were taken. release_held_frame_slots() gives them all back.
  int hold_frame_slots(int count);
  void release_held_frame_slots();

  // One pass of the task table; the tick lasts one camera period.
  TickResult tick();
  bool end_of_stream() const { return end_of_stream_; }

  // Bytes start-up obtains for this configuration (printed in the memory map).
  static std::size_t startup_bytes(const AppConfig& config);
  // Whether a policy runs the plan task.
  static bool uses_planner(DecisionPolicy policy);
  // TreeExpand's edge simulations per plan from the board's plan row:
  // budget_us * tree_budget_fraction / (max_plan_attempts_per_step * edge
  // cost), the edge cost PlanningConfig::edge_cost_us when set, else the
  // board's (BoardProfile::plan_edge_cost_us).
  static int plan_edge_budget(const PlanningConfig& planning, const BoardProfile& board);
  // The board this app runs the timetable of (AppConfig::board), and its row of a task.
  const BoardProfile& board() const { return board_profile(config_.board); }
  const TaskRow& task_row(TaskId id) const { return fw::task_row(board().rows, board().row_count, id); }
  // The board's timetable against the configured camera rate, as init()
  // found it: not ok (kOverPeriod) only for the workstation's table or in a
  // host replay whose ticks are not bound to the camera period
  // (AppConfig::tick_budget_us > 0); a board's is refused.
  const TimetableCheck& timetable() const { return timetable_; }
  void print_memory_map(std::FILE* out) const { pools_->print_memory_map(out); }
  const Scheduler& scheduler() const { return scheduler_; }
  // Host tools: see each task run (Scheduler::set_task_observer).
  void set_task_observer(TaskRunObserver* observer) { scheduler_.set_task_observer(observer); }
  const AppCounters& counters() const { return counters_; }
  const ExpansionDetector& detector() const { return detector_; }
  const PoolMatAllocator& mat_allocator() const { return mat_allocator_; }
  const MemoryPools& pools() const { return *pools_; }
  const FramePool& frame_pool() const { return frames_; }
  const char* error() const { return error_; }

 private:
  static TaskFunction task_function(TaskId id);
  static void capture_task(void* self);
  static void detect_task(void* self);
  static void motion_task(void* self);
  static void track_task(void* self);
  static void plan_task(void* self);
  static void decide_task(void* self);
  static void log_task(void* self);
  void step_obstacle_states();
  void take_states();
  // The first perception task of a tick makes the captured frame the
  // current one (firmware/frame_record.hpp); false when there is none.
  bool take_captured_frame();
  FrameState frame_state_at(std::int64_t t_us);
  void navigate(double now, bool stale, FaultReaction reaction, const VehicleState& state, bool state_ok);
  FaultReaction step_fault_watch(double now, bool stale, bool state_ok, const VehicleState& state);
  void hand_over_if_due(double now, FaultReaction reaction);
  bool fail(const char* message);
  bool init_planner();
  double now_s() const;

  const hal::Clock& schedule_clock_;
  Scheduler scheduler_;
  AppConfig config_{};
  hal::Camera* camera_ = nullptr;
  hal::Autopilot* autopilot_ = nullptr;
  DetectionSink* sink_ = nullptr;

  std::optional<StartupMemory> memory_;  // the one start-up allocation
  std::optional<MemoryPools> pools_;     // carved from it, then sealed
  FramePool frames_;
  PoolMatAllocator mat_allocator_;
  ByteArena detector_arena_;
  ExpansionDetector detector_;
  AvoidanceNavigator navigator_;
  ByteArena motion_arena_;
  ForeignCallObserver* observer_ = nullptr;  // sees every OpenCV call (tests count their heap use)
  MotionDetector motion_;
  MultiTargetTracker tracker_;
  MotionDetections motion_detections_;
  TrackReports tracks_;
  TrackReports reported_tracks_;
  ObstacleList obstacles_;
  PlanStage plan_;  // the execution loop (in the carved region "planner") and its obstacles
  PinholeIntrinsics camera_intrinsics_{};
  // The reported tracks' world-frame states for the plan task
  // (PlanningObstacleConfig::track_source), stepped by track.
  ObstacleStateEstimator state_estimator_;
  ObstacleStateReports obstacle_states_;
  bool use_state_estimator_ = false;
  Decision last_decision_{};
  ExpansionResult no_result_{};  // what the navigator sees without the free-zone branch
  std::uint32_t results_made_ = 0;          // detect task runs that produced a result
  std::uint32_t results_seen_by_decide_ = 0;

  // The frame capture read, waiting for detect, and the one detect took
  // (firmware/frame_record.hpp).
  FrameRecord captured_{};
  FrameRecord current_{};
  // The vehicle's states as the autopilot reports them; the state of the
  // frame before the captured one (its rotation's start).
  StateHistory state_history_;
  FrameState previous_frame_state_{};
  double last_detection_s_ = -1;
  VehicleState decided_state_{};
  bool perception_stale_ = true;  // until a decide step has run
  std::int64_t last_capture_index_ = -1;  // of the last delivered frame; -1: none or unknown

  // The fault state machine and what it is shown (firmware/fault_watch.hpp).
  FaultWatch fault_watch_;
  bool handover_sent_ = false;         // kHandOver sent in this hand-over episode
  bool handover_due_ = false;          // ... due in it (asked for until a driver takes it)
  std::size_t detect_row_ = 0;         // the scheduler's row of detect
  TimetableCheck timetable_{};
  hal::VelocitySetpoint last_setpoint_{};
  std::uint8_t* held_slots_[cap::kFramePoolSlots] = {};
  int held_slot_count_ = 0;

  hal::VehicleCommand last_command_ = hal::VehicleCommand::kContinueMission;
  double last_command_s_ = -1e9;
  bool end_of_stream_ = false;
  AppCounters counters_{};
  char error_[160] = "";
};

}  // namespace loom::fw
