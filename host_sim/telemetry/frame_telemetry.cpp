// See frame_telemetry.hpp.
#include "host_sim/telemetry/frame_telemetry.hpp"

#include <cmath>

#include "host_sim/telemetry/telemetry_generator.hpp"
#include "host_sim/telemetry/trajectory_state.hpp"

namespace loom::host {

std::vector<FrameTelemetry> frame_telemetry(const CameraTrajectory& trajectory, const std::vector<double>& capture_s,
                                            const SensorErrorModel& model, std::uint64_t seed) {
  std::vector<FrameTelemetry> out(capture_s.size());
  if (capture_s.empty()) return out;
  const auto us = [](double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e6)); };
  const std::vector<hal::sim::TelemetrySample> rows =
      generate_telemetry(model, seed, us(capture_s.front() - kTelemetryLead_s), us(capture_s.back()),
                         [&](std::int64_t t_us) { return state_on_trajectory(trajectory, t_us); });
  fw::StateHistory history;
  std::size_t next = 0;
  for (std::size_t i = 0; i < capture_s.size(); ++i) {
    const std::int64_t t_us = us(capture_s[i]);
    for (; next < rows.size() && rows[next].received_us <= t_us; ++next) history.push(rows[next].state);
    out[i].status = history.at(t_us, &out[i].state);
  }
  return out;
}

}  // namespace loom::host
