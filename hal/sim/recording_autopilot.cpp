// See recording_autopilot.hpp.
#include "hal/sim/recording_autopilot.hpp"

#include <cmath>
#include <cstdio>

namespace loom::hal::sim {
namespace {

bool all_finite(const float* values, int count) {
  for (int i = 0; i < count; ++i)
    if (!std::isfinite(values[i])) return false;
  return true;
}

bool state_is_finite(const hal::VehicleState& s) {
  const float angles[3] = {s.roll_rad, s.pitch_rad, s.yaw_rad};
  return all_finite(s.position_ned_m, 3) && all_finite(s.velocity_ned_mps, 3) && all_finite(angles, 3);
}

}  // namespace

const char* to_string(CommandKind kind) {
  switch (kind) {
    case CommandKind::kAttitude: return "attitude";
    case CommandKind::kVelocity: return "velocity";
    case CommandKind::kCommand: return "command";
  }
  return "?";
}

bool RecordingAutopilot::read_state(hal::VehicleState* out) {
  if (out == nullptr) return false;
  if (link_status_ == hal::LinkStatus::kDown) {
    ++link_down_refusals_;
    return false;
  }
  if (!state_.valid) return false;  // nothing usable sent yet: not a rejection
  if (!state_is_finite(state_)) {
    ++rejected_states_;
    return false;
  }
  *out = state_;
  return true;
}

bool RecordingAutopilot::accept(const CommandLogEntry& entry, bool values_finite) {
  if (link_status_ == hal::LinkStatus::kDown) {
    ++link_down_refusals_;
    return false;
  }
  if (!values_finite) {
    ++rejected_setpoints_;
    return false;
  }
  log_.push_back(entry);  // a full log counts the overflow; the send itself went through
  return true;
}

bool RecordingAutopilot::send_attitude(std::int64_t t_us, const hal::AttitudeSetpoint& setpoint) {
  CommandLogEntry entry;
  entry.t_us = t_us;
  entry.kind = CommandKind::kAttitude;
  entry.attitude = setpoint;
  const float values[4] = {setpoint.roll_rad, setpoint.pitch_rad, setpoint.yaw_rate_radps,
                           setpoint.climb_rate_mps};
  return accept(entry, all_finite(values, 4));
}

bool RecordingAutopilot::send_velocity(std::int64_t t_us, const hal::VelocitySetpoint& setpoint) {
  CommandLogEntry entry;
  entry.t_us = t_us;
  entry.kind = CommandKind::kVelocity;
  entry.velocity = setpoint;
  return accept(entry, all_finite(setpoint.velocity_ned_mps, 3) && std::isfinite(setpoint.yaw_rate_radps));
}

bool RecordingAutopilot::send_command(std::int64_t t_us, hal::VehicleCommand command) {
  CommandLogEntry entry;
  entry.t_us = t_us;
  entry.kind = CommandKind::kCommand;
  entry.command = command;
  return accept(entry, true);
}

bool RecordingAutopilot::write_csv(const char* path) const {
  if (path == nullptr) return false;
  std::FILE* file = std::fopen(path, "w");
  if (file == nullptr) return false;
  bool ok = std::fputs(
                "t_us,kind,roll_rad,pitch_rad,yaw_rate_radps,climb_rate_mps,vel_n_mps,vel_e_mps,vel_d_mps,command\n",
                file) >= 0;
  for (const CommandLogEntry& e : log_) {
    if (!ok) break;
    const long long t_us = e.t_us;
    const char* kind = to_string(e.kind);
    int n = 0;
    switch (e.kind) {
      case CommandKind::kAttitude:
        n = std::fprintf(file, "%lld,%s,%.9g,%.9g,%.9g,%.9g,,,,\n", t_us, kind,
                         static_cast<double>(e.attitude.roll_rad), static_cast<double>(e.attitude.pitch_rad),
                         static_cast<double>(e.attitude.yaw_rate_radps),
                         static_cast<double>(e.attitude.climb_rate_mps));
        break;
      case CommandKind::kVelocity:
        n = std::fprintf(file, "%lld,%s,,,%.9g,,%.9g,%.9g,%.9g,\n", t_us, kind,
                         static_cast<double>(e.velocity.yaw_rate_radps),
                         static_cast<double>(e.velocity.velocity_ned_mps[0]),
                         static_cast<double>(e.velocity.velocity_ned_mps[1]),
                         static_cast<double>(e.velocity.velocity_ned_mps[2]));
        break;
      case CommandKind::kCommand:
        n = std::fprintf(file, "%lld,%s,,,,,,,,%s\n", t_us, kind, hal::to_string(e.command));
        break;
    }
    ok = n > 0;
  }
  if (std::fclose(file) != 0) ok = false;
  return ok;
}

}  // namespace loom::hal::sim
