// The vehicle state a rendered sequence's frames get (docs/sensor-errors.md,
// "Where the errors apply"): the trajectory's truth through the sensor-error
// model (telemetry_generator.hpp), each row handed to the firmware's state
// history (firmware/state_history.hpp) once the companion has received it,
// and each frame given the state the history holds at its capture time, as
// the firmware's capture task does (docs/architecture.md, "The vehicle's
// state on every frame"). For the evaluations that feed an algorithm the
// vehicle's state without flying the firmware (loom_sim state-eval).
#pragma once
#include <cstdint>
#include <vector>

#include "core/vehicle_state.hpp"
#include "firmware/state_history.hpp"
#include "host_sim/render/pinhole_camera.hpp"
#include "host_sim/telemetry/sensor_error_model.hpp"

namespace loom::host {

struct FrameTelemetry {
  fw::StateStatus status = fw::StateStatus::kNone;
  VehicleState state;  // usable(status): the state at the frame's capture time
};

// One entry per capture time (seconds, increasing): the rows sampled from
// kTelemetryLead_s before the first frame to the last, a row received by a
// frame's capture time being in the history when that frame asks.
// `model` must be valid (sensor_error_model_problem empty).
std::vector<FrameTelemetry> frame_telemetry(const CameraTrajectory& trajectory, const std::vector<double>& capture_s,
                                            const SensorErrorModel& model, std::uint64_t seed);

}  // namespace loom::host
