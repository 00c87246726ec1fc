// The frames' vehicle states (host_sim/telemetry/frame_telemetry.hpp): with
// the errors off, the trajectory's truth at each capture time; with the
// default errors, the firmware's state history's answer, usable, off the
// truth by the model's errors and no more.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "host_sim/telemetry/frame_telemetry.hpp"
#include "host_sim/telemetry/trajectory_state.hpp"

using namespace loom::host;

namespace {

CameraTrajectory swaying() {
  CameraTrajectory path;
  path.north_m.rate = 0.8;
  path.east_m.amplitude = 0.1;
  path.east_m.hz = 0.3;
  path.down_m.offset = -40.0;
  path.yaw_rad.amplitude = 0.08;
  path.yaw_rad.hz = 0.2;
  return path;
}

}  // namespace

TEST_CASE("frame telemetry: exact, each frame gets the truth at its capture time") {
  const CameraTrajectory path = swaying();
  std::vector<double> times;
  for (int i = 0; i < 90; ++i) times.push_back(i / 30.0);
  const std::vector<FrameTelemetry> frames = frame_telemetry(path, times, exact_telemetry(), 1);
  REQUIRE(frames.size() == times.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CAPTURE(i);
    REQUIRE(loom::fw::usable(frames[i].status));
    const loom::VehicleState truth = state_on_trajectory(path, static_cast<std::int64_t>(std::llround(times[i] * 1e6)));
    CHECK(frames[i].state.position.x_m == doctest::Approx(truth.position.x_m).epsilon(1e-5));
    CHECK(frames[i].state.position.y_m == doctest::Approx(truth.position.y_m).epsilon(1e-5));
    CHECK(frames[i].state.velocity.vy_mps == doctest::Approx(truth.velocity.vy_mps).epsilon(1e-3));
    CHECK(frames[i].state.attitude.yaw_rad == doctest::Approx(truth.attitude.yaw_rad).epsilon(1e-5));
  }
}

TEST_CASE("frame telemetry: with the sensor errors, usable states off the truth by the model's errors") {
  const CameraTrajectory path = swaying();
  std::vector<double> times;
  for (int i = 0; i < 90; ++i) times.push_back(i / 30.0);
  const SensorErrorModel model;
  const std::vector<FrameTelemetry> a = frame_telemetry(path, times, model, 1);
  const std::vector<FrameTelemetry> b = frame_telemetry(path, times, model, 2);
  int usable = 0;
  double largest_velocity_error = 0.0, yaw_a = 0.0, yaw_b = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!loom::fw::usable(a[i].status) || !loom::fw::usable(b[i].status)) continue;
    ++usable;
    const loom::VehicleState truth = state_on_trajectory(path, static_cast<std::int64_t>(std::llround(times[i] * 1e6)));
    largest_velocity_error = std::fmax(largest_velocity_error, std::fabs(a[i].state.velocity.vx_mps - truth.velocity.vx_mps));
    CHECK(std::fabs(a[i].state.position.x_m - truth.position.x_m) < 1.0);  // 0.5 m after a minute, far less in 4 s
    yaw_a += a[i].state.attitude.yaw_rad - truth.attitude.yaw_rad;
    yaw_b += b[i].state.attitude.yaw_rad - truth.attitude.yaw_rad;
  }
  CHECK(usable > 80);  // a dropout or two at most
  CHECK(largest_velocity_error > 0.01);  // the errors are there
  CHECK(largest_velocity_error < 5.0 * model.velocity_noise_horizontal_mps);
  CHECK(std::fabs(yaw_a - yaw_b) / usable > 1e-4);  // each seed its own heading error
}
