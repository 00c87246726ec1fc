// One camera frame on its way down the timetable (firmware/task_table.hpp;
// docs/architecture.md, "One frame through the timetable"): what each task
// added to it, so that the next task asks the record, not a flag. capture
// fills a record (kCaptured), the first perception task of the tick takes it
// over (kTaken), detect runs on it (kDetected), motion
// adds its detections (kMoved), track its tracks (kTracked); decide notes
// the command and the decision it made while the frame was the current
// one (a board whose detect and motion take turns gives each frame one of
// the two: firmware/board_profiles.hpp); log hands the record to the sink and frees the slot (kEmpty). The
// results a record names live with the task that made them (the
// detector's last result, the tracker's reports, the planner's output)
// and hold until that task runs again; the record only points at them.
#pragma once
#include <cstdint>

#include "algo/expansion/expansion_result.hpp"
#include "algo/motion/motion_detector.hpp"
#include "algo/planning/decision.hpp"
#include "algo/planning/execution_loop.hpp"
#include "algo/tracking/obstacle_state_estimator.hpp"
#include "algo/tracking/track_reporting.hpp"
#include "core/camera_state.hpp"
#include "core/image_view.hpp"
#include "firmware/frame_health.hpp"
#include "firmware/state_history.hpp"
#include "hal/autopilot.hpp"
#include "hal/camera.hpp"


namespace loom::fw {

enum class FrameStage : std::uint8_t {
  kEmpty,     // no frame: the slot is free
  kCaptured,  // in a pool slot, its vehicle state found; no perception task has taken it
  kTaken,     // the current frame, assessed (DetectionApp::take_captured_frame)
  kDetected,  // detect ran: given to the detector when usable
  kMoved,     // motion ran on it (its detections and status set)
  kTracked,   // track stepped the tracks with its detections
};

struct FrameRecord {
  FrameStage stage = FrameStage::kEmpty;
  MutableGreyImage slot{};
  hal::CameraFrame frame{};
  FrameState state{};  // the vehicle at the capture time (firmware/state_history.hpp)
  // The camera then, from `state` and AppConfig::camera_mount (not valid
  // when the state is not usable): what the detectors predict the
  // vehicle's own image motion from (docs/ego-motion.md).
  CameraState camera{};
  // The frame's verdict when taken (firmware/frame_health.hpp); usable
  // frames (and frames of the wrong size, which the detectors refuse
  // themselves) go to the detectors; detect's result is `detection`.
  FrameVerdict verdict = FrameVerdict::kUsable;
  const ExpansionResult* detection = nullptr;
  // motion and track (seed 001 III.1-2).
  MotionFrameStatus motion_status = MotionFrameStatus::kWarmingUp;
  const MotionDetections* motion = nullptr;
  const TrackReports* tracks = nullptr;                  // the reported tracks
  const ObstacleStateReports* obstacle_states = nullptr; // their world-frame states (state estimator on)
  // plan and decide, while this frame was the current one.
  const ExecutionOutput* plan = nullptr;  // the planner's last output (null: no planner, or no state at its run)
  const Decision* decision = nullptr;     // navigation on: the decision's output
  hal::VehicleCommand command = hal::VehicleCommand::kContinueMission;  // the command in force

  bool usable() const {
    return stage >= FrameStage::kTaken && (verdict == FrameVerdict::kUsable || verdict == FrameVerdict::kWrongSize);
  }
};

}  // namespace loom::fw
