// See detection_app.hpp: start-up, the mission, the tick. The tasks are in
// app_perception.cpp (capture, detect, motion, track) and app_decision.cpp
// (plan, decide, log); the timetables are firmware/board_profiles.hpp.
#include "firmware/detection_app.hpp"

#include "firmware/heap_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/core.hpp>

namespace loom::fw {

std::size_t DetectionApp::startup_bytes(const AppConfig& config) {
  return FramePool::required_bytes(config.width_px, config.height_px) + PoolMatAllocator::required_bytes() +
         round_up_to_align(ExpansionDetector::arena_bytes_needed(config.detector, config.width_px, config.height_px)) +
         (config.motion_enabled
              ? round_up_to_align(MotionDetector::arena_bytes_needed(config.motion, config.width_px, config.height_px))
              : 0) +
         (config.navigation_enabled && uses_planner(config.decision_policy) ? round_up_to_align(sizeof(ExecutionLoop))
                                                                            : 0) +
         6 * kRegionAlign_bytes;
}

bool DetectionApp::uses_planner(DecisionPolicy policy) {
  return policy == DecisionPolicy::kReactiveOnly || policy == DecisionPolicy::kFull;
}

int DetectionApp::plan_edge_budget(const PlanningConfig& planning, const BoardProfile& board) {
  const TaskRow& plan = fw::task_row(board.rows, board.row_count, TaskId::kPlan);
  const double budget_us = static_cast<double>(plan.budget_us) * planning.tree_budget_fraction;
  const int attempts = std::max(planning.execution.max_plan_attempts_per_step, 1);
  const float edge_cost_us = planning.edge_cost_us > 0.0f ? planning.edge_cost_us : board.plan_edge_cost_us;
  const double edges = edge_cost_us > 0.0f ? budget_us / (attempts * edge_cost_us) : 0.0;
  return std::max(1, static_cast<int>(edges));
}

TaskFunction DetectionApp::task_function(TaskId id) {
  switch (id) {
    case TaskId::kCapture: return &capture_task;
    case TaskId::kDetect: return &detect_task;
    case TaskId::kMotion: return &motion_task;
    case TaskId::kTrack: return &track_task;
    case TaskId::kPlan: return &plan_task;
    case TaskId::kDecide: return &decide_task;
    case TaskId::kLog: return &log_task;
  }
  return nullptr;  // the scheduler refuses a row without a function
}

bool DetectionApp::fail(const char* message) {
  std::snprintf(error_, sizeof error_, "%s", message);
  return false;
}

double DetectionApp::now_s() const { return static_cast<double>(schedule_clock_.now_us()) * 1e-6; }

bool DetectionApp::init(const AppConfig& config, hal::Camera* camera, hal::Autopilot* autopilot, DetectionSink* sink,
                        ForeignCallObserver* observer) {
  config_ = config;
  // The detector's frame counts (ladder rungs, hysteresis window, hold) are
  // periods of the camera's nominal rate, measured on the frames' times.
  config_.detector.nominal_frame_rate_hz = config_.camera_rate_hz;
  config_.detector.alarm = vehicle_alarm_config(config_);
  observer_ = observer;
  camera_ = camera;
  autopilot_ = autopilot;
  sink_ = sink;
  if (camera_ == nullptr || autopilot_ == nullptr) return fail("camera and autopilot are required");
  if (!(config_.camera_rate_hz > 0.0 && config_.camera_rate_hz <= 1000.0)) return fail("camera_rate_hz out of range");
  if (camera_->width_px() != config_.width_px || camera_->height_px() != config_.height_px)
    return fail("camera frame size differs from the configured size");

  // OpenCV on the calling thread only: the cooperative loop's timing is
  // then the tasks' own, and results do not depend on a thread pool.
  cv::setNumThreads(0);
  keep_freed_heap_memory();

  memory_.emplace(startup_bytes(config_));
  if (!memory_->ok()) return fail("start-up memory refused by the system");
  pools_.emplace(*memory_);
  if (!frames_.init(*pools_, config_.width_px, config_.height_px)) return fail("frame pool refused");
  if (!mat_allocator_.init(*pools_)) return fail("OpenCV matrix pool refused");
  const std::size_t detector_bytes =
      ExpansionDetector::arena_bytes_needed(config_.detector, config_.width_px, config_.height_px);
  auto* detector_memory = static_cast<std::byte*>(pools_->carve("detector", detector_bytes, kRegionAlign_bytes));
  if (detector_memory == nullptr) return fail("detector region refused");
  detector_arena_ = ByteArena(detector_memory, detector_bytes);
  if (!detector_.init(config_.detector, config_.width_px, config_.height_px, &detector_arena_, &mat_allocator_,
                      observer))
    return fail("detector refused its configuration (image size, ROI or feature type)");
  detector_arena_.seal();
  // The camera every consumer of the frames uses: the calibration, else
  // square pixels from the frontal detector's diagonal field of view.
  const PinholeIntrinsics intrinsics = config_.camera_intrinsics.fx_px > 0
                                       ? config_.camera_intrinsics
                                       : intrinsics_from_diagonal_fov(config_.width_px, config_.height_px,
                                                                      config_.detector.camera_fov_diag_deg);
  if (config_.motion_enabled) {
    // The motion detector predicts the vehicle's own image motion with it
    // (its ego-motion rules, docs/moving-obstacles.md), unless given its own.
    if (!(config_.motion.camera.fx_px > 0)) config_.motion.camera = intrinsics;
    const std::size_t motion_bytes =
        MotionDetector::arena_bytes_needed(config_.motion, config_.width_px, config_.height_px);
    auto* motion_memory =
        motion_bytes > 0 ? static_cast<std::byte*>(pools_->carve("motion", motion_bytes, kRegionAlign_bytes)) : nullptr;
    if (motion_memory == nullptr) return fail("motion detector region refused");
    motion_arena_ = ByteArena(motion_memory, motion_bytes);
    if (!motion_.init(config_.motion, config_.width_px, config_.height_px, &motion_arena_))
      return fail("motion detector refused its configuration");
    motion_arena_.seal();
    tracker_ = MultiTargetTracker(config_.tracker);
  }
  if (config_.navigation_enabled) {
    AvoidanceNavigatorConfig nav = config_.navigator;
    nav.camera = intrinsics;
    nav.hover_area_per_threshold = config_.detector.hover_area_ratio / config_.detector.area_ratio_threshold;
    nav.hover_size_per_threshold = config_.detector.hover_size_ratio / config_.detector.size_ratio_threshold;
    navigator_ = AvoidanceNavigator(nav);
    camera_intrinsics_ = nav.camera;
    if (uses_planner(config_.decision_policy) && !init_planner()) return fail("planner region refused");
    use_state_estimator_ = uses_planner(config_.decision_policy) && config_.motion_enabled &&
                           config_.planning.obstacles.track_source == TrackObstacleSource::kStateEstimator;
    if (use_state_estimator_) {
      ObstacleStateEstimatorConfig states;
      states.camera = nav.camera;
      state_estimator_ = ObstacleStateEstimator(states);
    }
  }

  // The scheduler's rows from the board's timetable (firmware/board_profiles.hpp),
  // checked again at the camera rate configured: the compile-time check
  // holds at the profile's own rate only.
  const BoardProfile& b = board();
  // A board's table that does not fit the camera is refused. Kept and
  // reported instead (timetable()): the development host's (not a flight
  // target, BoardProfile::instructions_per_s 0) and a host replay that lets
  // every task run each tick (tick_budget_us > 0: not bound to the period).
  timetable_ = check_timetable(b.rows, b.row_count, config_.camera_rate_hz);
  const bool not_binding = config_.tick_budget_us > 0 || !(b.instructions_per_s > 0);
  if (!timetable_.ok() && !(not_binding && timetable_.error == TimetableError::kOverPeriod))
    return fail(to_string(timetable_.error));
  const double period_us = 1e6 / config_.camera_rate_hz;
  Task table[kTaskIdCount];
  for (std::size_t i = 0; i < b.row_count; ++i) {
    const TaskRow& row = b.rows[i];
    if (row.id == TaskId::kDetect) detect_row_ = i;
    table[i] = Task{task_function(row.id),      this,        row.name,
                    config_.camera_rate_hz / row.frames_per_run, row.budget_us, row.priority,
                    static_cast<std::int64_t>(std::llround(row.phase_frames * period_us))};
  }
  // Half a frame of tolerance keeps each task on its own frames whatever
  // the rounding of the period and of its interval (Scheduler::init).
  const TableCheck check =
      scheduler_.init(Span<const Task>(table, b.row_count), static_cast<std::int64_t>(period_us / 2));
  if (!check.ok()) return fail(to_string(check.error));
  fault_watch_ = FaultWatch(config_.faults, config_.width_px, config_.height_px);
  pools_->seal();
  return true;
}

int DetectionApp::hold_frame_slots(int count) {
  int taken = 0;
  while (taken < count && held_slot_count_ < cap::kFramePoolSlots && frames_.available() > 0) {
    held_slots_[held_slot_count_++] = frames_.acquire().data;
    ++taken;
  }
  return taken;
}

void DetectionApp::release_held_frame_slots() {
  while (held_slot_count_ > 0) frames_.release(held_slots_[--held_slot_count_]);
}

// The execution loop with its tree and trajectories, in a region of its
// own (printed in the memory map); TreeExpand's budget from the plan row.
bool DetectionApp::init_planner() {
  void* memory = pools_->carve("planner", sizeof(ExecutionLoop), alignof(ExecutionLoop));
  if (memory == nullptr) return false;
  PlanningConfig& p = config_.planning;
  p.execution.edge_budget_per_plan = plan_edge_budget(p, board());
  if (config_.decision_policy == DecisionPolicy::kReactiveOnly) p.execution.tree_expand_enabled = false;
  // The execution loop's tick is the plan task's period.
  p.execution.command_latency_s =
      static_cast<float>(task_row(TaskId::kPlan).frames_per_run / config_.camera_rate_hz);
  plan_.init(memory, p, camera_intrinsics_);
  return true;
}

bool DetectionApp::load_path(const NedPoint& start, const NedPoint* waypoints, int count) {
  if (!config_.navigation_enabled || !navigator_.load_path(start, waypoints, count)) return false;
  return plan_.load_mission(start, Span<const NedPoint>(waypoints, static_cast<std::size_t>(count)));
}

bool DetectionApp::load_hover(const NedPoint& point, double duration_s) {
  if (!config_.navigation_enabled) return false;
  navigator_.load_hover(point, duration_s);
  return navigator_.phase() == NavPhase::kHoldHover;
}

TickResult DetectionApp::tick() {
  const auto period_us = static_cast<std::int64_t>(std::llround(1e6 / config_.camera_rate_hz));
  return scheduler_.tick(period_us, config_.tick_budget_us > 0 ? config_.tick_budget_us : period_us);
}

}  // namespace loom::fw
