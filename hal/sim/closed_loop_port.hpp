// Simulation port, closed loop: the camera and autopilot drivers
// of a simulated flight. They are thin: the simulator (host_sim) owns the
// world, the renderer and the vehicle model and plugs them in through the
// two small interfaces below, so that the firmware app sees exactly the
// hal::Camera and hal::Autopilot it sees on the target.
//
//   simulator --FrameSource--> SimCamera    --hal::Camera-->    firmware app
//   simulator <-SimVehicle---- SimAutopilot <-hal::Autopilot--  firmware app
//
// SimAutopilot validates like a flight controller (RecordingAutopilot: NaN
// states are not handed out, NaN setpoints are refused, both counted; a
// link set down refuses everything) and forwards what it accepts.
#pragma once
#include <cstdint>

#include "hal/autopilot.hpp"
#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/sim/recording_autopilot.hpp"

namespace loom::hal::sim {

// What the simulator's vehicle takes and reports.
class SimVehicle {
 public:
  virtual ~SimVehicle() = default;
  virtual void apply_attitude(const hal::AttitudeSetpoint& setpoint) = 0;
  virtual void apply_velocity(const hal::VelocitySetpoint& setpoint) = 0;
  // kHover: a zero velocity setpoint; kContinueMission: nothing (the
  // simulator has no mission of its own).
  virtual void apply_command(hal::VehicleCommand command) = 0;
  virtual hal::VehicleState state() const = 0;
};

// The simulator's frames: the one for time t_us, written into `out`
// (exactly width x height). False when the flight is over (end of stream).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual int width_px() const = 0;
  virtual int height_px() const = 0;
  virtual bool frame_at(std::int64_t t_us, const MutableGreyImage& out) = 0;
};

class SimCamera final : public hal::Camera {
 public:
  SimCamera(FrameSource& source, const hal::Clock& clock) : source_(source), clock_(clock) {}
  int width_px() const override { return source_.width_px(); }
  int height_px() const override { return source_.height_px(); }
  hal::CameraStatus next_frame(const MutableGreyImage& destination, hal::CameraFrame* out) override;
  const char* last_error() const override { return error_; }

 private:
  FrameSource& source_;
  const hal::Clock& clock_;
  std::uint32_t sequence_ = 0;
  const char* error_ = "";
};

class SimAutopilot final : public hal::Autopilot {
 public:
  explicit SimAutopilot(SimVehicle& vehicle) : vehicle_(vehicle) {}
  bool read_state(hal::VehicleState* out) override;
  bool send_attitude(std::int64_t t_us, const hal::AttitudeSetpoint& setpoint) override;
  bool send_velocity(std::int64_t t_us, const hal::VelocitySetpoint& setpoint) override;
  bool send_command(std::int64_t t_us, hal::VehicleCommand command) override;
  hal::LinkStatus link_status() const override { return link_.link_status(); }

  void set_link_status(hal::LinkStatus status) { link_.set_link_status(status); }
  // The validating recorder (its log holds the first cap::kMaxCommandLogEntries sends).
  const RecordingAutopilot& link() const { return link_; }

 private:
  SimVehicle& vehicle_;
  RecordingAutopilot link_;
};

}  // namespace loom::hal::sim
