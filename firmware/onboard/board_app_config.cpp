// See onboard_config.hpp: the firmware app's configuration and the
// camera's intrinsics from loom_flight's keys (docs/onboard.md,
// "Configuration keys", the notes on the field of view and the intrinsics).
#include <cmath>

#include "core/math_constants.hpp"
#include "firmware/onboard/onboard_config.hpp"

namespace loom::fw::onboard {

PinholeIntrinsics camera_intrinsics(const OnboardConfig& config) {
  if (config.fx_px <= 0) return intrinsics_from_diagonal_fov(config.width_px, config.height_px, diagonal_fov_deg(config));
  PinholeIntrinsics camera;
  camera.fx_px = config.fx_px;
  camera.fy_px = config.fy_px > 0 ? config.fy_px : config.fx_px;
  camera.cx_px = config.cx_px > 0 ? config.cx_px : 0.5 * config.width_px;
  camera.cy_px = config.cy_px > 0 ? config.cy_px : 0.5 * config.height_px;
  camera.width_px = config.width_px;
  camera.height_px = config.height_px;
  return camera;
}

double diagonal_fov_deg(const OnboardConfig& config) {
  if (config.fx_px <= 0) return config.fov_diag_deg;
  const double w = config.width_px, h = config.height_px;
  const double half_diagonal_px = 0.5 * std::sqrt(w * w + h * h);
  return 2.0 * std::atan(half_diagonal_px / config.fx_px) * 180.0 / kPi;
}

AppConfig to_app_config(const OnboardConfig& config) {
  AppConfig app;
  app.board = static_cast<BoardId>(config.board);
  app.width_px = config.width_px;
  app.height_px = config.height_px;
  app.camera_rate_hz = config.fps_hz;
  app.detector.camera_fov_diag_deg = diagonal_fov_deg(config);
  if (config.fx_px > 0) app.camera_intrinsics = camera_intrinsics(config);
  app.max_detection_age_s = config.max_detection_age_s;
  app.motion_enabled = config.motion != 0;
  // fly: the navigator flies the vehicle (velocity setpoints every tick);
  // advisory and replay: hover / continue commands to an autopilot that
  // flies its own mission.
  app.navigation_enabled = config.run_mode() == Mode::kFly;
  app.navigator.avoidance.safety_clearance_m = static_cast<float>(config.safety_margin_m);
  // As the closed-loop flights do (host_sim/flight/flight.cpp): the mission's
  // cruise speed is also what the avoidance's theta = 1 means.
  app.navigator.path.cruise_speed_mps = static_cast<float>(config.cruise_speed_mps);
  app.navigator.avoidance.forward_speed_mps = static_cast<float>(config.cruise_speed_mps);
  parse_decision_policy(config.policy, &app.decision_policy);  // checked by the key table
  app.navigator.max_altitude_m = static_cast<float>(config.max_altitude_m);
  app.faults.handover_after_s = config.handover_after_s;
  return app;
}

}  // namespace loom::fw::onboard
