// See fault_driver.hpp.
#include "host_sim/flight/fault_driver.hpp"

#include <limits>

#include "firmware/task_table.hpp"
#include "host_sim/flight/flight.hpp"

namespace loom::host {

FlightFaultDriver::FlightFaultDriver(const std::vector<FaultInjection>& injections, hal::Camera& camera,
                                     std::uint64_t seed, bool real_task_time)
    : injections_(injections), was_active_(injections.size(), false), faulty_camera_(camera, seed) {
  timer_.real = real_task_time;
}

hal::sim::CameraFault camera_fault_of(InjectedFault kind) {
  using hal::sim::CameraFault;
  switch (kind) {
    case InjectedFault::kCameraStall: return CameraFault::kStall;  // nothing is captured
    case InjectedFault::kDroppedFrames: return CameraFault::kDrop;  // captured, nothing arrives
    case InjectedFault::kFrozenFrame: return CameraFault::kFrozen;  // the driver's old buffer, whatever the sensor sees
    case InjectedFault::kCorruptFrame: return CameraFault::kCorrupt;  // the bytes, whatever the light
    case InjectedFault::kSaturatedFrames: return CameraFault::kSaturated;
    case InjectedFault::kDarkFrames: return CameraFault::kDark;
    default: return CameraFault::kNone;
  }
}

bool FlightFaultDriver::active(InjectedFault kind, double t_s) const {
  for (const FaultInjection& f : injections_)
    if (f.kind == kind && f.active_at(t_s)) return true;
  return false;
}

void FlightFaultDriver::before_tick(double t_s, std::int64_t t_us, fw::DetectionApp* app,
                                    hal::sim::SimAutopilot* autopilot, EventLog* log) {
  for (std::size_t i = 0; i < injections_.size(); ++i) {
    const bool on = injections_[i].active_at(t_s);
    if (on != was_active_[i]) log->add(t_s, "inject %s %s", to_string(injections_[i].kind), on ? "start" : "end");
    was_active_[i] = on;
  }
  // One camera fault at a time; stacked ones compose by precedence, the
  // first of kCameraFaultPrecedence active wins (docs/faults.md,
  // "Stacked faults").
  using hal::sim::CameraFault;
  CameraFault camera_fault = CameraFault::kNone;
  for (const InjectedFault kind : kCameraFaultPrecedence)
    if (camera_fault == CameraFault::kNone && active(kind, t_s)) camera_fault = camera_fault_of(kind);
  faulty_camera_.set_fault(camera_fault);
  autopilot->set_link_status(active(InjectedFault::kLinkLoss, t_s) ? hal::LinkStatus::kDown : hal::LinkStatus::kUp);
  nan_state_ = active(InjectedFault::kNanState, t_s);
  state_jump_ = active(InjectedFault::kStateJump, t_s);
  overrun_active_ = active(InjectedFault::kDetectOverrun, t_s);
  overrun_added_ = false;
  const bool hold = active(InjectedFault::kPoolExhaustion, t_s);
  if (hold && !slots_held_) app->hold_frame_slots(cap::kFramePoolSlots);
  if (!hold && slots_held_) app->release_held_frame_slots();
  slots_held_ = hold;
  // The autopilot runs its own loop: its failsafe sees the time before the tick's sends.
  autopilot->poll(t_us);
}

void FlightFaultDriver::enter() {
  if (!overrun_active_ || overrun_added_) return;
  overrun_added_ = true;
  // The flights run the app's default board (AppConfig::board).
  const fw::BoardProfile& board = fw::board_profile(fw::AppConfig{}.board);
  const fw::TaskRow& detect = fw::task_row(board.rows, board.row_count, fw::TaskId::kDetect);
  timer_.offset_us += static_cast<std::int64_t>(kInjectedOverrunFactor * static_cast<double>(detect.budget_us));
}

VehicleState FlightFaultDriver::reported_state(const VehicleState& truth) const {
  VehicleState s = truth;
  if (state_jump_) {
    s.position.y_m += static_cast<float>(kInjectedStateJump_m);
    s.velocity.vy_mps += static_cast<float>(kInjectedStateJump_mps);
  }
  if (nan_state_) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    s.position = NedPoint{nan, nan, nan};
    s.velocity = NedVelocity{nan, nan, nan};
  }
  return s;
}

void FlightFaultDriver::after_tick(double t_s, const fw::DetectionApp& app, const hal::sim::SimAutopilot& autopilot,
                                   EventLog* log, FlightResult* result) {
  const fw::FaultStep& step = app.last_fault_step();
  for (int k = 0; k < fw::kFaultKindCount; ++k) {
    const auto kind = static_cast<fw::FaultKind>(k);
    if (step.raised & (1u << k)) log->add(t_s, "fault %s raised reaction=%s", to_string(kind), to_string(step.reaction));
    if (step.cleared & (1u << k)) log->add(t_s, "fault %s cleared reaction=%s", to_string(kind), to_string(step.reaction));
  }
  FaultTick tick;
  tick.t_s = t_s;
  tick.active_faults = app.fault_monitor().active_mask();
  tick.reaction = app.fault_monitor().reaction();
  tick.setpoint = app.last_setpoint().velocity;
  tick.autopilot_failsafe = autopilot.failsafe_active();
  tick.handed_over = autopilot.handed_over();
  tick.autopilot_holds = autopilot.holding();
  const FaultTick* last = result->fault_ticks.empty() ? nullptr : &result->fault_ticks.back();
  if (tick.autopilot_failsafe && (last == nullptr || !last->autopilot_failsafe))
    log->add(t_s, "autopilot failsafe: hold (no setpoint for the offboard-loss timeout)");
  if (tick.handed_over && (last == nullptr || !last->handed_over))
    log->add(t_s, tick.autopilot_holds ? "handed over: the autopilot's hold flies"
                                       : "handed over over a dead link: the hold is requested, the failsafe holds meanwhile");
  result->fault_ticks.push_back(tick);
}

}  // namespace loom::host
