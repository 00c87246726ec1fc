// DetectionApp's perception tasks (firmware/task_table.hpp): capture reads
// a frame into a pool slot and finds the vehicle's state at its capture
// time; the first of detect and motion that runs takes the frame over (its
// health assessed); detect runs the frontal detector on it (seed 000);
// motion and track add the moving obstacles (seed 001 III.1-2). Each task moves the frame's record one stage on
// (firmware/frame_record.hpp).
#include "firmware/detection_app.hpp"

#include "algo/common/ego_motion.hpp"
#include "algo/common/rotation.hpp"
#include "firmware/deliberate_slowdown.hpp"

namespace loom::fw {

void DetectionApp::capture_task(void* self) {
  auto& app = *static_cast<DetectionApp*>(self);
  if (app.end_of_stream_) return;
  if (app.captured_.stage == FrameStage::kCaptured) {  // detect has not caught up: this frame would overwrite it
    ++app.counters_.frames_dropped_busy;
    return;
  }
  const MutableGreyImage slot = app.frames_.acquire();
  if (slot.data == nullptr) {  // the fault watch sees it in the pool's exhausted count
    ++app.counters_.frames_dropped_busy;
    return;
  }
  hal::CameraFrame frame;
  const hal::CameraStatus status = app.camera_->next_frame(slot, &frame);
  if (status == hal::CameraStatus::kOk) {
    // Frames lost before this one: the jump of the sensor's capture index.
    frame.frames_dropped_before = 0;
    if (frame.capture_index >= 0 && app.last_capture_index_ >= 0) {
      // Both indices are >= 0, so their difference cannot overflow (unlike
      // last + 1 at the largest index); one that goes back or wraps is a reset.
      if (frame.capture_index - app.last_capture_index_ > 1) {
        const std::int64_t lost = frame.capture_index - app.last_capture_index_ - 1;
        frame.frames_dropped_before = lost > 0xFFFFFFFFll ? 0xFFFFFFFFu : static_cast<std::uint32_t>(lost);
        app.counters_.frames_lost += frame.frames_dropped_before;
        ++app.counters_.capture_gaps;
      } else if (frame.capture_index <= app.last_capture_index_) {
        ++app.counters_.capture_index_resets;
      }
    }
    app.last_capture_index_ = frame.capture_index;
    app.take_states();
    app.captured_ = FrameRecord{};
    app.captured_.stage = FrameStage::kCaptured;
    app.captured_.slot = slot;
    app.captured_.frame = frame;
    app.captured_.state = app.frame_state_at(frame.timestamp_us);
    app.captured_.camera = usable(app.captured_.state.status)
                               ? camera_state(app.captured_.state.state, app.config_.camera_mount)
                               : CameraState{};
    ++app.counters_.frames_captured;
    return;
  }
  app.frames_.release(slot.data);
  if (status == hal::CameraStatus::kEndOfStream) app.end_of_stream_ = true;
  if (status == hal::CameraStatus::kError) ++app.counters_.camera_errors;
}

// The states the autopilot reported since the last tick into the history.
void DetectionApp::take_states() {
  VehicleState states[cap::kStatesPerTick];
  const std::size_t n = autopilot_->read_new_states(states, cap::kStatesPerTick);
  const std::int64_t now_us = schedule_clock_.now_us();
  for (std::size_t i = 0; i < n; ++i) {
    if (!state_history_.push(states[i])) continue;
    ++counters_.states_taken;
    if (sink_ != nullptr) sink_->on_state(states[i], now_us);
  }
}

// The frame's state at its capture time and the rotation since the frame
// before it (docs/architecture.md, "The vehicle's state on every frame").
FrameState DetectionApp::frame_state_at(std::int64_t t_us) {
  FrameState fs;
  fs.status = state_history_.at(t_us, &fs.state);
  if (usable(fs.status) && usable(previous_frame_state_.status)) {
    const Eigen::Vector3d w = relative_rotation_body(previous_frame_state_.state.attitude, fs.state.attitude);
    fs.has_rotation = true;
    fs.rotation_since_previous = BodyRotation{float(w.x()), float(w.y()), float(w.z())};
  }
  ++counters_.frame_states[static_cast<int>(fs.status)];
  previous_frame_state_ = fs;
  return fs;
}

// The frame capture filled becomes the current one, its health assessed.
// Whichever perception task runs first in the tick takes it: detect, or
// motion on the frames detect leaves to it (firmware/board_profiles.hpp).
bool DetectionApp::take_captured_frame() {
  if (captured_.stage != FrameStage::kCaptured) return false;
  if (current_.stage != FrameStage::kEmpty)  // log never ran: free its frame before reusing the record
    frames_.release(current_.slot.data);
  current_ = captured_;
  captured_ = FrameRecord{};
  current_.stage = FrameStage::kTaken;
  // Dark, saturated and garbled frames never reach the detectors: they
  // would measure the noise. They do not refresh the detection time either,
  // so a run of them also ends in the stale hover. A frame of the wrong
  // size goes on, and each detector refuses it itself (ExpansionSkip::kBadFrame).
  current_.verdict = fault_watch_.assess(current_.frame.image);
  if (!current_.usable()) ++counters_.unusable_frames;
  return true;
}

void DetectionApp::detect_task(void* self) {
  auto& app = *static_cast<DetectionApp*>(self);
  app.take_captured_frame();
  FrameRecord& rec = app.current_;
  if (rec.stage != FrameStage::kTaken) return;
  rec.stage = FrameStage::kDetected;
  if (!rec.usable()) return;
  const hal::CameraFrame& f = rec.frame;
  const ExpansionResult& r =
      app.detector_.process(f.image, static_cast<double>(f.timestamp_us) * 1e-6, f.source_id, rec.camera);
  deliberate_slowdown(f.image);  // off (returns at once) unless a test build sets it
  rec.detection = &r;
  ++app.results_made_;
  if (r.skip != ExpansionSkip::kBadFrame) app.last_detection_s_ = app.now_s();
  if (r.skip == ExpansionSkip::kNone) ++app.counters_.frames_evaluated;
  if (r.obstacle) ++app.counters_.obstacle_frames;
  if (r.hover) ++app.counters_.hover_frames;
}

// Moving obstacles, seed 001 III.1: on the current frame (detect's, or
// taken here on the frames detect does not run; still in its slot until log
// releases it), with its camera state for the detector's ego-motion rules
// (not valid: the image-only detector). With motion off it still takes the
// frame, so that a board whose detect runs on every other frame logs the others.
void DetectionApp::motion_task(void* self) {
  auto& app = *static_cast<DetectionApp*>(self);
  app.take_captured_frame();
  FrameRecord& rec = app.current_;
  const bool fresh = rec.stage == FrameStage::kTaken || rec.stage == FrameStage::kDetected;
  if (!app.config_.motion_enabled || !fresh || !rec.usable()) return;
  const hal::CameraFrame& f = rec.frame;
  rec.motion_status = app.motion_.process(f.image, static_cast<double>(f.timestamp_us) * 1e-6,
                                          &app.motion_detections_, nullptr, app.observer_, rec.camera);
  rec.motion = &app.motion_detections_;
  rec.stage = FrameStage::kMoved;
  ++app.counters_.motion_frames;
  if (rec.motion_status == MotionFrameStatus::kBackgroundFitFailed ||
      rec.motion_status == MotionFrameStatus::kTooFewCorners || rec.motion_status == MotionFrameStatus::kTooFewTracks)
    ++app.counters_.motion_failures;
}

// Seed 001 III.2: the detections into tracks, then the one obstacle list.
// A frame without a background model gives no detections: the tracks coast.
void DetectionApp::track_task(void* self) {
  auto& app = *static_cast<DetectionApp*>(self);
  FrameRecord& rec = app.current_;
  const bool moved = app.config_.motion_enabled && rec.stage == FrameStage::kMoved;
  if (moved) {
    BoundingBox boxes[cap::kMaxMotionClusters];
    std::size_t n = 0;
    for (const MotionDetection& d : app.motion_detections_) boxes[n++] = d.box();
    if (rec.motion_status != MotionFrameStatus::kOk) n = 0;
    const bool warming = rec.motion_status == MotionFrameStatus::kWarmingUp ||
                         rec.motion_status == MotionFrameStatus::kNotInitialised ||
                         rec.motion_status == MotionFrameStatus::kBadFrame ||
                         rec.motion_status == MotionFrameStatus::kBadTimestamp;
    if (!warming) {
      const double t_s = static_cast<double>(rec.frame.timestamp_us) * 1e-6;
      app.tracker_.step(t_s, Span<const BoundingBox>(boxes, n), &app.tracks_);
    }
    app.reported_tracks_.clear();
    for (const TrackReport& t : app.tracks_) {
      const double evidence = t.updated ? -1.0 : app.motion_.changed_fraction(t.box());
      if (report_track(t, evidence, app.config_.track_reporting)) {
        app.reported_tracks_.push_back(t);
      } else {
        ++app.counters_.coasting_held_back;
      }
    }
    rec.tracks = &app.reported_tracks_;
    rec.stage = FrameStage::kTracked;
  }
  build_obstacle_list(app.detector_.last(), app.reported_tracks_, &app.obstacles_);
  if (app.use_state_estimator_ && moved) {
    app.step_obstacle_states();
    rec.obstacle_states = &app.obstacle_states_;
  }
}

// The reported tracks' states in the world frame, from the vehicle's own
// motion (docs/obstacle-state.md); without a usable vehicle state, or when
// the estimator refuses the step, the plan task sees no moving obstacle
// from the tracks this frame (counted by the estimator).
void DetectionApp::step_obstacle_states() {
  VehicleState state;
  if (!autopilot_->read_state(&state) || !state.valid) {
    obstacle_states_.clear();
    return;
  }
  const double t_s = static_cast<double>(current_.frame.timestamp_us) * 1e-6;
  if (!state_estimator_.step(t_s, state, Span<const TrackReport>(reported_tracks_.data(), reported_tracks_.size()),
                             {}, &obstacle_states_))
    obstacle_states_.clear();
}

}  // namespace loom::fw
