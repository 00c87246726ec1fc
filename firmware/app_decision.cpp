// DetectionApp's decision tasks (firmware/task_table.hpp): plan steps the
// execution loop of seed 001 III.3 (firmware/plan_stage.hpp); decide steps
// the fault watch, hands over when Loom has lost its view of the vehicle,
// and sends the one command or velocity setpoint (docs/architecture.md,
// "Decision"); log hands the current frame's record to the sink and frees
// its slot.
#include "firmware/detection_app.hpp"

#include <cmath>

namespace loom::fw {

// Seed 001 III.3: the plan stage's step on a valid state (PlanStage).
void DetectionApp::plan_task(void* self) {
  auto& app = *static_cast<DetectionApp*>(self);
  if (!app.plan_.active()) return;
  VehicleState state;
  if (!app.autopilot_->read_state(&state) || !state.valid) {
    ++app.counters_.plan_invalid_states;
    app.plan_.skip();
    return;
  }
  PlanObstacleInputs inputs;
  inputs.detection = &app.detector_.last();
  inputs.obstacles = &app.obstacles_;
  inputs.obstacle_states = app.use_state_estimator_ ? &app.obstacle_states_ : nullptr;
  app.plan_.step(app.now_s(), state, inputs);
  ++app.counters_.plan_runs;
}

void DetectionApp::decide_task(void* self) {
  auto& app = *static_cast<DetectionApp*>(self);
  const double now = app.now_s();
  VehicleState state;
  if (!app.autopilot_->read_state(&state)) {
    ++app.counters_.invalid_states;
    state.valid = false;
  }

  const ExpansionResult& r = app.detector_.last();
  // Until the first frame is processed, start-up time counts as the last
  // detection: a camera that never delivers leads to hover, not to flying blind.
  if (app.last_detection_s_ < 0) app.last_detection_s_ = now;
  const bool stale = now - app.last_detection_s_ > app.config_.max_detection_age_s;
  app.decided_state_ = state;
  app.perception_stale_ = stale;
  const FaultReaction reaction = app.step_fault_watch(now, stale, state.valid, state);
  app.hand_over_if_due(now, reaction);
  app.current_.plan = app.plan_.in_force();
  if (app.config_.navigation_enabled) {
    app.navigate(now, stale, reaction, state, state.valid);
    app.current_.decision = &app.last_decision_;
    return;
  }
  // Without navigation the autopilot flies the mission: every reaction
  // from hover up is its hover (before a hand-over, the hand-over's zero
  // velocity).
  hal::VehicleCommand command = hal::VehicleCommand::kContinueMission;
  if (stale) {
    command = hal::VehicleCommand::kHover;
    ++app.counters_.stale_hovers;
  } else if (r.obstacle || r.hover || reaction >= FaultReaction::kHover) {
    command = hal::VehicleCommand::kHover;
  }
  const bool changed = command != app.last_command_;
  const bool refresh_due = now - app.last_command_s_ >= 1.0 / app.config_.command_refresh_hz;
  if (!changed && !refresh_due) return;
  if (!app.autopilot_->send_command(app.schedule_clock_.now_us(), command)) {
    ++app.counters_.commands_refused;  // tried again next tick: the change is still pending
    return;
  }
  ++app.counters_.commands_sent;
  app.last_command_ = command;
  app.last_command_s_ = now;
}

// The fault watch's step on this tick (docs/faults.md): the decide step's
// own reads and the counters it takes differences of; the reaction in
// force out, and its counts.
FaultReaction DetectionApp::step_fault_watch(double now, bool stale, bool state_ok, const VehicleState& state) {
  DecideReads reads;
  reads.t_s = now;
  reads.perception_stale = stale;
  reads.link_down = autopilot_->link_status() == hal::LinkStatus::kDown;
  reads.state_ok = state_ok;
  if (state_ok) reads.state = state;
  FaultCounts counts;
  counts.frames_lost = counters_.frames_lost;
  counts.pool_exhausted = frames_.exhausted_count();
  counts.detect_overruns = scheduler_.task_stats(detect_row_).overruns;
  const FaultStep& step = fault_watch_.step(reads, counts);
  for (int k = 0; k < kFaultKindCount; ++k)
    if (step.raised & (1u << k)) ++counters_.fault_onsets[k];
  ++counters_.fault_reaction_steps[static_cast<int>(step.reaction)];
  return step.reaction;
}

// kHandOver in force and no view of the vehicle (no valid state, no link,
// one after the other or both) without a break for handover_after_s: the
// autopilot's hold is asked for, once per episode (docs/faults.md,
// "Hand-over"). Until then the reaction is the zero velocity of navigate()
// or the kHover command. Once due it stays due while the reaction is in
// force: a driver that refuses it now (a link that refuses sends) is asked
// again every step, also after the view is back.
void DetectionApp::hand_over_if_due(double now, FaultReaction reaction) {
  if (reaction != FaultReaction::kHandOver) {
    handover_sent_ = false;
    handover_due_ = false;
    return;
  }
  if (handover_sent_) return;
  if (!handover_due_ && fault_watch_.monitor().view_lost_for_s(now) < config_.faults.handover_after_s - 1e-6) return;
  handover_due_ = true;
  if (!autopilot_->send_command(schedule_clock_.now_us(), hal::VehicleCommand::kHandOver)) {
    ++counters_.commands_refused;  // tried again next step (a link that refuses now may carry it later)
    return;
  }
  handover_sent_ = true;
  ++counters_.handovers;
  ++counters_.commands_sent;
}

// Closed loop: one navigator step, one velocity setpoint (every tick: an
// offboard link expects a steady stream, PX4 leaves offboard below 2 Hz).
// Without a usable state the navigator holds (zero velocity).
// A fault's reaction from hover up stops the navigator as stale perception
// does (kStaleHold, zero velocity, the decision's hover branch).
void DetectionApp::navigate(double now, bool stale, FaultReaction reaction, const VehicleState& state,
                            bool state_ok) {
  const bool stop = stale || reaction >= FaultReaction::kHover;
  NavigatorInput in;
  in.t_s = now;
  in.state_valid = state_ok;
  in.position = state.position;
  in.velocity = state.velocity;
  in.roll_rad = state.attitude.roll_rad;
  in.pitch_rad = state.attitude.pitch_rad;
  in.yaw_rad = state.attitude.yaw_rad;
  in.perception_stale = stop;
  const DecisionBranches branches = branches_for(config_.decision_policy);
  // Without the free-zone branch the navigator flies the mission only: it
  // is not shown the detector's results.
  in.result = branches.free_zone ? &detector_.last() : &no_result_;
  in.new_result = branches.free_zone && results_made_ != results_seen_by_decide_;
  results_seen_by_decide_ = results_made_;
  if (stale) ++counters_.stale_hovers;
  const NavigatorOutput out = navigator_.step(in);
  DecisionInput d;
  d.hover_condition = detector_.last().hover;
  d.perception_stale = stop;
  d.planner = plan_.in_force();
  d.navigator = &out;
  const ExpansionResult& frontal = detector_.last();
  if (frontal.obstacle && frontal.ttc_s > 0.0 && std::isfinite(frontal.ttc_s))
    d.frontal_ttc_s = static_cast<float>(frontal.ttc_s);
  if (d.planner != nullptr && plan_.loop() != nullptr) {
    const Span<const PredictedObstacle> checked = plan_.loop()->checked_obstacles();
    const int k = d.planner->prediction.obstacle_index;
    d.planner_threat_still = d.planner->prediction.collision && k >= 0 &&
                             static_cast<std::size_t>(k) < checked.size() && is_still(checked[std::size_t(k)]);
  }
  last_decision_ = decide(d, branches);
  ++counters_.decisions[static_cast<std::size_t>(last_decision_.source)];
  // The planner flies: the navigator's sidestep and return are stale.
  if (last_decision_.source == DecisionSource::kReplannedPath || last_decision_.source == DecisionSource::kReactive)
    navigator_.yield_to_planner(plan_.output().waypoint_index);
  hal::VelocitySetpoint setpoint;
  setpoint.velocity = last_decision_.velocity;
  setpoint.yaw_rate_radps = last_decision_.yaw_rate_radps;
  last_setpoint_ = setpoint;
  if (autopilot_->send_velocity(schedule_clock_.now_us(), setpoint)) {
    ++counters_.setpoints_sent;
  } else {
    ++counters_.setpoints_refused;
  }
  if (sink_ != nullptr) sink_->on_navigation(schedule_clock_.now_us(), out);
}

void DetectionApp::log_task(void* self) {
  auto& app = *static_cast<DetectionApp*>(self);
  FrameRecord& rec = app.current_;
  if (rec.stage == FrameStage::kEmpty) return;
  rec.command = app.last_command_;
  if (app.sink_ != nullptr && rec.stage >= FrameStage::kMoved)
    app.sink_->on_tracks(rec.frame, rec.motion_status, app.reported_tracks_);
  if (app.sink_ != nullptr) app.sink_->on_frame(rec.frame, app.detector_.last(), rec.command, rec.state);
  app.frames_.release(rec.slot.data);
  rec = FrameRecord{};
}

}  // namespace loom::fw
