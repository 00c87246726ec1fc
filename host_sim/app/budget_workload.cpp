// See budget_workload.hpp.
#include "host_sim/app/budget_workload.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/math_constants.hpp"
#include "hal/sim/pgm_io.hpp"
#include "host_sim/render/approach_scene.hpp"
#include "host_sim/render/intruder_scene.hpp"
#include "host_sim/replay/replay.hpp"

namespace loom::host {

namespace {

// The vehicle flies above the planner's lowest altitude (Airspace::min_altitude_m, 2 m).
constexpr double kFlightAltitude_m = 3.0;
// The mission: straight north, far past the rendered obstacle.
constexpr double kMissionLength_m = 40.0;

bool render_approach(const BudgetWorkloadSpec& spec, const std::string& dir, std::string* error) {
  ApproachSpec a;
  a.width_px = spec.width_px;
  a.height_px = spec.height_px;
  a.fps = spec.frame_rate_hz;
  a.textures_dir = "";  // procedural: the gate must not depend on ../shared
  ApproachScene scene;
  if (!scene.init(a, error)) return false;
  if (::mkdir(dir.c_str(), 0755) != 0) {
    *error = "cannot create " + dir;
    return false;
  }
  std::vector<std::uint8_t> pixels(std::size_t(spec.width_px) * std::size_t(spec.height_px));
  const MutableGreyImage image{pixels.data(), spec.width_px, spec.height_px, spec.width_px};
  const int first = scene.frame_count() > spec.frames_per_set ? scene.frame_count() - spec.frames_per_set : 0;
  for (int i = first; i < scene.frame_count(); ++i) {
    const std::string path = dir + "/frame_" + std::to_string(i - first + 1) + ".pgm";
    if (!scene.render(i, image, nullptr) ||
        hal::sim::write_pgm(path.c_str(), GreyImageView{pixels.data(), spec.width_px, spec.height_px,
                                                        spec.width_px}) != hal::sim::PgmError::kOk) {
      *error = "cannot render or write " + path;
      return false;
    }
  }
  return true;
}

IntruderSetSpec intruder_spec(const BudgetWorkloadSpec& spec) {
  IntruderSetSpec s;
  s.width_px = spec.width_px;
  s.height_px = spec.height_px;
  s.fps = spec.frame_rate_hz;
  s.frames = spec.frames_per_set;
  s.seed = 1;
  s.textures_dir = "";
  return s;
}

// Where the vehicle is at t_s: the rendered camera's path in NED, at the
// flight altitude.
struct VehiclePath {
  bool intruders = false;
  IntruderSequence sequence;
  double approach_speed_mps = ApproachSpec{}.speed_mps;
  VehicleState at(double t_s) const {
    VehicleState s;
    s.valid = true;
    s.position.z_m = static_cast<float>(-kFlightAltitude_m);
    if (intruders) {
      const CameraPose pose = sequence.clip.camera.pose_at(t_s);
      const WorldVec p = pose.position_ned_m;
      const WorldVec v = sequence.clip.camera.velocity_at(t_s);
      // The camera's attitude too (it looks along the body's forward axis,
      // host_sim/telemetry/trajectory_state.hpp): the motion detector
      // predicts the background's rotation from it (docs/ego-motion.md).
      s.attitude = Attitude{static_cast<float>(pose.roll_rad), static_cast<float>(pose.pitch_rad),
                            static_cast<float>(std::remainder(pose.yaw_rad, 2.0 * kPi))};
      s.position.x_m = static_cast<float>(p.x);
      s.position.y_m = static_cast<float>(p.y);
      s.velocity.vx_mps = static_cast<float>(v.x);
      s.velocity.vy_mps = static_cast<float>(v.y);
    } else {
      s.position.x_m = static_cast<float>(approach_speed_mps * t_s);
      s.velocity.vx_mps = static_cast<float>(approach_speed_mps);
    }
    return s;
  }
};

// The set's replay through the firmware app, its vehicle state following
// the rendered camera, along a mission 40 m north of its start: navigation
// on under the full decision policy, so every task of the timetable runs;
// CSV rows without pictures (a host replay's, host_sim/replay/detection_picture.hpp:
// loom_flight's log task draws none, and the budget is the board's); up to
// the tick that captured the last frame (the tick that then finds the end
// of the stream runs every task on nothing and is not part of the workload).
bool run_set(const BudgetWorkloadSpec& spec, const std::string& set, const std::string& dir, const VehiclePath& path,
             fw::TaskRunObserver* observer, std::string* error) {
  ReplayOptions options;
  options.recording_dir = dir + "/" + set;
  options.out_dir = dir + "/out_" + set;
  options.frame_rate_hz = spec.frame_rate_hz;
  options.board = spec.board;
  options.rate_from_timestamps = false;
  options.write_pictures = false;
  options.max_frames = -1;
  options.tick_budget_us = 3600LL * 1000000LL;  // every task every tick, however slow under valgrind
  options.report = nullptr;
  const VehicleState start = path.at(0);
  options.mission = {start.position, NedPoint{start.position.x_m + static_cast<float>(kMissionLength_m),
                                              start.position.y_m, start.position.z_m}};
  options.vehicle_state = [&](double t_s) { return path.at(t_s); };
  options.task_observer = observer;
  ReplaySummary summary;
  return run_replay(options, &summary, error);
}

}  // namespace

bool render_budget_sets(const BudgetWorkloadSpec& spec, const std::string& dir, std::string* error) {
  if (!render_approach(spec, dir + "/approach", error)) return false;
  IntruderSequence sequence;
  return make_intruder_sequence(intruder_spec(spec), 0, &sequence, error) &&
         render_intruder_recording(sequence, dir + "/intruders", error);
}

bool run_budget_workload(const BudgetWorkloadSpec& spec, const std::string& dir, fw::TaskRunObserver* observer,
                         std::string* error) {
  VehiclePath approach;
  if (!run_set(spec, "approach", dir, approach, observer, error)) return false;
  VehiclePath intruders;
  intruders.intruders = true;
  if (!make_intruder_sequence(intruder_spec(spec), 0, &intruders.sequence, error)) return false;
  return run_set(spec, "intruders", dir, intruders, observer, error);
}

}  // namespace loom::host
