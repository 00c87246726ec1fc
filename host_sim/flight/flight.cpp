// See flight.hpp.
#include "host_sim/flight/flight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hal/sim/closed_loop_port.hpp"
#include "hal/sim/host_clock.hpp"
#include "host_sim/flight/encounter.hpp"
#include "host_sim/flight/event_log.hpp"
#include "host_sim/flight/fault_driver.hpp"
#include "host_sim/flight/flight_world.hpp"
#include "host_sim/render/world_renderer.hpp"
#include "host_sim/replay/replay.hpp"
#include "host_sim/telemetry/telemetry_feed.hpp"
#include "host_sim/telemetry/trajectory_state.hpp"

namespace loom::host {
namespace {



double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The vehicle model behind the simulated autopilot.
class ModelVehicle final : public hal::sim::SimVehicle {
 public:
  explicit ModelVehicle(QuadrotorModel& model) : model_(model) {}
  void apply_attitude(const hal::AttitudeSetpoint& setpoint) override { model_.set_attitude(setpoint); }
  void apply_velocity(const hal::VelocitySetpoint& setpoint) override { model_.set_velocity(setpoint); }
  void apply_command(hal::VehicleCommand command) override {
    if (command == hal::VehicleCommand::kHover) model_.set_velocity(hal::VelocitySetpoint{});
  }
  // What the firmware is told: the telemetry received by the tick's time
  // (docs/sensor-errors.md, "Where the errors apply"), then the state
  // faults; the truth only when a flight turns the telemetry off.
  VehicleState state() const override {
    const VehicleState reported = feed != nullptr ? feed->received_by(now_us) : model_.vehicle_state();
    return faults != nullptr ? faults->reported_state(reported) : reported;
  }
  const FlightFaultDriver* faults = nullptr;  // the state faults, when injected
  TelemetryFeed* feed = nullptr;
  std::int64_t now_us = 0;  // the tick's time (schedule clock)

 private:
  QuadrotorModel& model_;
};

// The frame of the current tick, rendered by the simulator before the tick
// (the render is the simulator's work, not the capture task's).
class PrerenderedFrames final : public hal::sim::FrameSource {
 public:
  PrerenderedFrames(int width_px, int height_px)
      : width_px_(width_px), height_px_(height_px), pixels_(std::size_t(width_px) * std::size_t(height_px)) {}
  int width_px() const override { return width_px_; }
  int height_px() const override { return height_px_; }
  bool frame_at(std::int64_t /*t_us*/, const MutableGreyImage& out) override {
    if (finished_) return false;
    for (int y = 0; y < height_px_; ++y)
      std::copy_n(pixels_.data() + std::size_t(y) * std::size_t(width_px_), width_px_, out.row(y));
    return true;
  }
  MutableGreyImage buffer() { return MutableGreyImage{pixels_.data(), width_px_, height_px_, width_px_}; }
  void finish() { finished_ = true; }

 private:
  int width_px_, height_px_;
  std::vector<std::uint8_t> pixels_;
  bool finished_ = false;
};

// Collects the app's navigation events and the detector's flags.
class FlightSink final : public fw::DetectionSink {
 public:
  void on_frame(const hal::CameraFrame& /*frame*/, const ExpansionResult& /*result*/,
                hal::VehicleCommand /*command*/, const fw::FrameState& /*state*/) override {}
  void on_navigation(std::int64_t /*t_us*/, const NavigatorOutput& output) override {
    last = output;
    events |= output.events;
  }
  NavigatorOutput last{};
  std::uint32_t events = 0;
};

// Does the object's projected bounding box overlap the ROI? One that
// straddles the camera plane fills the view on that side: it does.
bool object_in_roi(const WorldRenderer& renderer, const CameraPose& pose, const SceneObject& object,
                   double t_s, const PixelRect& roi) {
  PixelBox b;
  const int in_front = project_box(renderer.camera(), pose, object_bounds(object, t_s), 0.0, &b);
  if (in_front < 8) return in_front > 0;
  return b.x_px + b.w_px >= roi.x && b.x_px <= roi.x + roi.width && b.y_px + b.h_px >= roi.y &&
         b.y_px <= roi.y + roi.height;
}

bool load_mission(const Scenario& scenario, fw::DetectionApp* app) {
  if (scenario.kind == ScenarioKind::kHover)
    return app->load_hover(scenario.waypoints_ned.back(), scenario.hold_duration_s);
  return app->load_path(scenario.start_ned, scenario.waypoints_ned.data(), int(scenario.waypoints_ned.size()));
}

// One outcome per object, nothing encountered yet.
void prepare_outcomes(const Scenario& scenario, const World& world, FlightResult* result) {
  const std::size_t object_count = world.objects.size();
  result->obstacles.resize(object_count);
  for (std::size_t i = 0; i < object_count; ++i) {
    ObstacleOutcome& o = result->obstacles[i];
    o.object_index = int(i);
    o.obstacle_class = world.objects[i].obstacle_class;
    o.untextured = world.objects[i].untextured;
    o.test_obstacle = is_test_obstacle(scenario, i);
  }
}

// A tick is one camera period, flown by the model in whole steps.
struct TickTiming {
  double period_s = 0.0;
  std::int64_t period_us = 0;
  int steps_per_tick = 1;
  double step_s = 0.0;
  int max_ticks = 0;
};

TickTiming tick_timing(const Scenario& scenario, const FlightOptions& options) {
  TickTiming timing;
  timing.period_s = 1.0 / scenario.camera.fps_hz;
  timing.period_us = static_cast<std::int64_t>(std::llround(1e6 * timing.period_s));
  timing.steps_per_tick = std::max(1, int(std::lround(timing.period_s / options.vehicle.step_s)));
  timing.step_s = timing.period_s / timing.steps_per_tick;
  timing.max_ticks = int(std::ceil(scenario.max_duration_s / timing.period_s));
  return timing;
}


// The nearest object within range whose projection overlaps the ROI
// (index -1 when none).
struct NearestObject {
  int index = -1;
  double distance_m = 0.0;
};

NearestObject nearest_in_roi(const WorldRenderer& renderer, const World& world, const CameraPose& pose,
                             double t, const PixelRect& roi, double range_m) {
  NearestObject nearest;
  nearest.distance_m = range_m;
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    const double d = distance_to_object_m(world.objects[i], t, pose.position_ned_m);
    if (d > nearest.distance_m || !object_in_roi(renderer, pose, world.objects[i], t, roi)) continue;
    nearest.index = int(i);
    nearest.distance_m = d;
  }
  return nearest;
}

void log_navigation(double t, const NavigatorOutput& nav, std::uint32_t events, const AvoidanceNavigator& navigator,
                    NavPhase* last_phase, EventLog* log) {
  if (events & kNavEventEpisodeStart)
    log->add(t, "maneuver lateral=%s vertical=%s range_estimate_m=%.2f", to_string(nav.lateral),
             to_string(nav.vertical), nav.range_estimate_m);
  if (events & kNavEventHover) log->add(t, "hover (obstacle very close or no free zone)");
  if (events & kNavEventBackward) log->add(t, "backward maneuver");
  if (events & kNavEventEpisodeEnd) log->add(t, "episode end: return to path planned");
  if (events & kNavEventWaypoint) log->add(t, "waypoint reached (%zu of %zu in the list)",
                                           navigator.path().active_index(), navigator.path().waypoints().size());
  if (nav.phase != *last_phase && (nav.phase == NavPhase::kStaleHold)) log->add(t, "stale perception: hold");
  *last_phase = nav.phase;
}

FlightSample flight_sample(double t, const QuadrotorState& s, NavPhase phase, bool flag, const NearestObject& nearest,
                           const ExpansionResult& r) {
  FlightSample sample;
  sample.t_s = t;
  for (int k = 0; k < 3; ++k) {
    sample.position_ned_m[k] = s.position_ned_m[k];
    sample.velocity_ned_mps[k] = s.velocity_ned_mps[k];
  }
  sample.roll_rad = s.roll_rad;
  sample.pitch_rad = s.pitch_rad;
  sample.yaw_rad = s.yaw_rad;
  sample.phase = phase;
  sample.obstacle = flag;
  sample.nearest_object = nearest.index;
  sample.nearest_distance_m = nearest.index >= 0 ? nearest.distance_m : -1.0;
  sample.keypoints = r.keypoints;
  sample.kept = r.kept;
  sample.ttc_s = r.ttc_s;
  sample.margin = r.margin;
  sample.ratio_c = r.ratio_c;
  sample.relative_ratio_c = r.relative_ratio_c;
  sample.trigger = r.trigger;
  return sample;
}

// Where the vehicle's navigation puts it at t_s: the newest telemetry row
// received by then (the true centre without telemetry or before the first row).
WorldVec navigated_centre(TelemetryFeed* feed, const WorldVec& centre, double t_s) {
  if (feed == nullptr) return centre;
  const VehicleState s = feed->received_by(static_cast<std::int64_t>(std::llround(t_s * 1e6)));
  if (!s.valid || !is_finite(s.position)) return centre;
  return WorldVec{s.position.x_m, s.position.y_m, s.position.z_m};
}

// The vehicle flies the period under the setpoint just sent, the outcome
// judged after every step; true when the flight has ended (every object hit
// is marked).
bool fly_period(const World& world, const TickTiming& timing, const FlightOptions& options, QuadrotorModel* model,
                TelemetryFeed* feed, OutcomeCheck* outcome, FlightResult* result, EventLog* log) {
  for (int k = 0; k < timing.steps_per_tick; ++k) {
    const QuadrotorState before = model->state();
    model->step(timing.step_s);
    if (feed != nullptr) feed->add_truth(model->vehicle_state());
    const QuadrotorState& s = model->state();
    const WorldVec centre = centre_of(s);
    const double dx = s.position_ned_m[0] - before.position_ned_m[0], dy = s.position_ned_m[1] - before.position_ned_m[1],
                 dz = s.position_ned_m[2] - before.position_ned_m[2];
    result->path_length_m += std::sqrt(dx * dx + dy * dy + dz * dz);
    for (std::size_t i : options.intruder_objects) {
      const double d = distance_to_object_m(world.objects[i], s.t_s, centre);
      if (d < result->min_separation_m) result->min_separation_m = d;
      if (d < options.safety_radius_m && !result->safety_violated) {
        result->safety_violated = true;
        log->add(s.t_s, "safety zone violated object=%zu separation_m=%.2f", i, d);
      }
    }
    if (outcome->step(s.t_s, centre, navigated_centre(feed, centre, s.t_s), true, log,
                      [&](std::size_t i) { result->obstacles[i].hit = true; }))
      return true;
  }
  return false;
}

void collect_task_times(const fw::Scheduler& scheduler, FlightResult* result) {
  for (std::size_t i = 0; i < scheduler.task_count(); ++i) {
    FlightResult::TaskTimes times;
    times.name = scheduler.task(i).name;
    times.budget_us = scheduler.task(i).budget_us;
    times.stats = scheduler.task_stats(i);
    result->tasks.push_back(times);
  }
}

// The closed loop, one tick at a time: render, tick the app, score its
// flag against the truth, log, fly the period.
struct FlightLoop {
  const Scenario& scenario;
  const FlightOptions& options;
  const World& world;
  const WorldRenderer& renderer;
  QuadrotorModel& model;
  PrerenderedFrames& frames;
  hal::SteppedClock& schedule_clock;
  FlightSink& sink;
  fw::DetectionApp& app;
  EventLog& log;
  FlightResult* result;
  TickTiming timing;
  OutcomeCheck outcome;
  std::uint64_t seed = 0;
  FlightFaultDriver* faults = nullptr;
  hal::sim::SimAutopilot* autopilot = nullptr;
  ModelVehicle* vehicle = nullptr;
  bool was_obstacle = false;
  NavPhase last_phase = NavPhase::kIdle;

  int plan_task_index = -1;
  std::uint32_t plan_runs_seen = 0;
  ExecutionStatus last_plan_status = ExecutionStatus::kIdle;
  DecisionSource last_source = DecisionSource::kMission;

  std::uint32_t last_state_id_logged = 0;  // states are logged once, at their first report (ids grow)

  bool run_tick(int tick);  // false when the flight has ended
  void record_planner(double t);
  void record_state_births(double t);
  void score_flag(double t, bool flag, const NearestObject& nearest, const ExpansionResult& r);
};

// Truth: credit a flag to the nearest object in the ROI.
void FlightLoop::score_flag(double t, bool flag, const NearestObject& nearest, const ExpansionResult& r) {
  if (nearest.index >= 0) {
    ObstacleOutcome& o = result->obstacles[std::size_t(nearest.index)];
    o.encountered = true;
    if (flag && !o.detected) {
      o.detected = true;
      o.detection_distance_m = nearest.distance_m;
      o.detection_t_s = t;
      log.add(t, "detection object=%d class=%s%s true_distance_m=%.2f ttc_s=%.2f", nearest.index,
              to_string(o.obstacle_class), o.untextured ? " untextured" : "", nearest.distance_m, r.ttc_s);
    }
  } else if (flag) {
    ++result->false_alarm_frames;
    if (!was_obstacle) log.add(t, "false_alarm (no object in the ROI within %.1f m)", options.detection_range_m);
  }
  was_obstacle = flag;
}

// The plan task's run time (host timer) whenever it ran, the tree's use,
// and the planner's and the decision's changes in the event log.
void FlightLoop::record_planner(double t) {
  const Decision& d = app.last_decision();
  if (d.source != last_source) {
    log.add(t, "decision %s", to_string(d.source));
    last_source = d.source;
  }
  if (plan_task_index < 0 || app.planner() == nullptr) return;
  const fw::TaskStats& stats = app.scheduler().task_stats(std::size_t(plan_task_index));
  if (stats.runs == plan_runs_seen) return;
  plan_runs_seen = stats.runs;
  result->plan_times_ms.push_back(static_cast<double>(stats.last_time_us) * 1e-3);
  const ExecutionOutput& out = app.plan_output();
  result->max_tree_nodes_used = std::max(result->max_tree_nodes_used, out.last_expand.nodes_used);
  if (out.status != last_plan_status &&
      (out.status == ExecutionStatus::kPlanned || out.status == ExecutionStatus::kCommitted ||
       out.status == ExecutionStatus::kReplanned || out.status == ExecutionStatus::kReactive ||
       out.status == ExecutionStatus::kNoPath))
  {
    log.add(t, "planner %s obstacles=%zu nodes=%d predicted=%s in_s=%.2f risk=%.3f", to_string(out.status),
            app.plan_obstacles().size(), out.last_expand.nodes_used, to_string(out.prediction.violation),
            out.prediction.time_s, out.risk.probability);
    // The obstacle predicted, as the planner sees it relative to the vehicle now.
    const Span<const PredictedObstacle> seen = app.planner()->checked_obstacles();
    const int k = out.prediction.obstacle_index;
    if (out.prediction.violation == Violation::kObstacle && k >= 0 && std::size_t(k) < seen.size()) {
      const PredictedObstacle& o = seen[std::size_t(k)];
      const double* p = model.state().position_ned_m;
      // The true object nearest that centre (box surface distance) and its distance from the vehicle.
      int nearest = -1;
      double nearest_m = 1e9, vehicle_m = 0.0;
      auto box_distance = [](const WorldBox& b, double x, double y, double z) {
        const double dx = std::max({b.min.x - x, 0.0, x - b.max.x}), dy = std::max({b.min.y - y, 0.0, y - b.max.y});
        const double dz = std::max({b.min.z - z, 0.0, z - b.max.z});
        return std::sqrt(dx * dx + dy * dy + dz * dz);
      };
      for (std::size_t i = 0; i < world.objects.size(); ++i) {
        const WorldBox b = object_bounds(world.objects[i], t);
        const double gap_m = box_distance(b, o.position.x_m, o.position.y_m, o.position.z_m);
        if (gap_m < nearest_m) {
          nearest_m = gap_m;
          nearest = static_cast<int>(i);
          vehicle_m = box_distance(b, p[0], p[1], p[2]);
        }
      }
      log.add(t, "  obstacle %d at (%.2f %.2f %.2f) m from the vehicle, velocity (%.2f %.2f %.2f) m/s, radius %.2f m, "
                 "sigma %.2f m %.2f m/s; nearest true object %d, %.2f m from its surface, %.2f m from the vehicle",
              k, o.position.x_m - p[0], o.position.y_m - p[1], o.position.z_m - p[2], o.velocity.vx_mps,
              o.velocity.vy_mps, o.velocity.vz_mps, o.radius_m, o.position_std_m, o.velocity_std_mps, nearest,
              nearest_m, vehicle_m);
    }
  }
  last_plan_status = out.status;
}

// Each new obstacle state once, against the true object nearest its line
// of sight (by angle from the vehicle): whose it is, and its range error.
void FlightLoop::record_state_births(double t) {
  const double* p = model.state().position_ned_m;
  for (const ObstacleStateReport& r : app.obstacle_states()) {
    if (r.track_id <= last_state_id_logged) continue;
    last_state_id_logged = r.track_id;
    const double range = r.relative_position_ned_m.norm();
    if (!(range > 0.0)) continue;
    int best = -1;
    double best_cos = -2.0, true_range = 0.0;
    for (std::size_t i = 0; i < world.objects.size(); ++i) {
      const WorldBox b = object_bounds(world.objects[i], t);
      const double dx = (b.min.x + b.max.x) / 2 - p[0], dy = (b.min.y + b.max.y) / 2 - p[1],
                   dz = (b.min.z + b.max.z) / 2 - p[2];
      const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double c = (dx * r.relative_position_ned_m.x() + dy * r.relative_position_ned_m.y() +
                        dz * r.relative_position_ned_m.z()) / (n * range);
      if (c > best_cos) {
        best_cos = c;
        best = static_cast<int>(i);
        true_range = n;
      }
    }
    log.add(t, "state %u range %.2f m (std %.2f) speed %.2f m/s; nearest line of sight: object %d %s at %.1f deg, "
               "%.2f m", r.track_id, range, r.range_std_m, r.velocity_ned_mps.norm(), best,
            best >= 0 ? (world.objects[std::size_t(best)].velocity_mps.x != 0.0 ||
                                 world.objects[std::size_t(best)].velocity_mps.y != 0.0 ||
                                 world.objects[std::size_t(best)].velocity_mps.z != 0.0
                             ? "moving"
                             : "still")
                      : "-",
            std::acos(std::clamp(best_cos, -1.0, 1.0)) * 57.29578, true_range);
  }
}

bool FlightLoop::run_tick(int tick) {
  const double t = tick * timing.period_s;
  schedule_clock.set_us(std::int64_t(tick) * timing.period_us);
  vehicle->now_us = std::int64_t(tick) * timing.period_us;
  const CameraPose pose = camera_pose(model.state());
  const double w0 = wall_s();
  render_or_reuse(options.frame_cache, renderer, world, model.state(), tick, t, mix_seed(seed, std::uint64_t(tick)),
                  frames.buffer());
  const double w1 = wall_s();
  sink.events = 0;
  faults->before_tick(t, std::int64_t(tick) * timing.period_us, &app, autopilot, &log);
  app.tick();
  faults->after_tick(t, app, *autopilot, &log, result);
  const double w2 = wall_s();
  result->render_wall_s += w1 - w0;
  result->app_wall_s += w2 - w1;
  ++result->frames;

  const ExpansionResult& r = app.detector().last();
  // The module's Obs this tick: the detector's flag or the navigator's early warning.
  const bool flag = r.frame_index == std::int64_t(tick) + 1 && (r.obstacle || sink.last.obstacle_seen);
  if (flag) ++result->obstacle_frames;
  const NearestObject nearest = nearest_in_roi(renderer, world, pose, t, r.roi, options.detection_range_m);
  score_flag(t, flag, nearest, r);

  const NavigatorOutput& nav = sink.last;
  log_navigation(t, nav, sink.events, app.navigator(), &last_phase, &log);
  if (options.keep_samples) result->samples.push_back(flight_sample(t, model.state(), nav.phase, flag, nearest, r));
  record_planner(t);
  record_state_births(t);
  const bool ended = fly_period(world, timing, options, &model, vehicle->feed, &outcome, result, &log);
  result->duration_s = model.state().t_s;
  return !ended;
}

}  // namespace

void set_planner_vehicle_model(const Scenario& scenario, fw::PlanningConfig* p) {
  p->limits.velocity_time_constant_s = 0.5f;
  p->limits.max_accel_mps2 = 2.0f;
  p->limits.max_horizontal_speed_mps = 3.5f;
  p->limits.max_climb_rate_mps = 0.7f;
  p->limits.max_descent_rate_mps = 0.7f;
  p->rrt.cruise_speed_mps = static_cast<float>(scenario.cruise_speed_mps);
  const QuadrotorParams body;
  p->safety.vehicle_radius_m = 0.5f * static_cast<float>(std::max(body.body_width_m, body.body_length_m));
}

void set_planner_airspace(const Scenario& scenario, fw::PlanningConfig* p) {
  const Environment& env = scenario.world.environment;
  const float body_m = p->safety.vehicle_radius_m + p->safety.margin_m;
  p->airspace.min_altitude_m = 0.5f;
  if (env.kind == EnvironmentKind::kIndoor) {
    p->airspace.max_altitude_m = static_cast<float>(env.ceiling_m) - body_m;
    p->airspace.north_min_m = static_cast<float>(env.room_min_x_m) + body_m;
    p->airspace.north_max_m = static_cast<float>(env.room_max_x_m) - body_m;
    p->airspace.east_min_m = -static_cast<float>(env.room_half_width_m) + body_m;
    p->airspace.east_max_m = static_cast<float>(env.room_half_width_m) - body_m;
  } else {
    p->airspace.max_altitude_m = 10.0f;
    p->airspace.north_min_m = static_cast<float>(env.room_min_x_m);
    p->airspace.north_max_m = static_cast<float>(env.room_max_x_m) - body_m;
    p->airspace.east_min_m = -20.0f;
    p->airspace.east_max_m = 20.0f;
  }
}

void set_planner_for_scenario(const Scenario& scenario, fw::AppConfig* app) {
  if (!fw::DetectionApp::uses_planner(app->decision_policy)) return;
  set_planner_vehicle_model(scenario, &app->planning);
  set_planner_airspace(scenario, &app->planning);
}

fw::AppConfig flight_app_config(const Scenario& scenario, const fw::AppConfig& base) {
  fw::AppConfig config = base;
  config.width_px = scenario.camera.width_px;
  config.height_px = scenario.camera.height_px;
  config.camera_rate_hz = scenario.camera.fps_hz;
  config.detector.camera_fov_diag_deg = scenario.camera.fov_diag_deg;
  config.navigation_enabled = true;
  // The campaign measures the frontal detector and the avoidance; the
  // moving-obstacle tasks (measured on the intruder sets) would add about
  // 9 ms a frame to every flight.
  config.motion_enabled = false;
  config.navigator.path.cruise_speed_mps = static_cast<float>(scenario.cruise_speed_mps);
  config.navigator.avoidance.forward_speed_mps = static_cast<float>(scenario.cruise_speed_mps);
  // Every task runs every tick whatever the host's speed (determinism);
  // overruns and load are still counted against the camera period.
  config.tick_budget_us = 3600LL * 1000000LL;
  return config;
}

bool fly_scenario(const Scenario& scenario, const FlightOptions& options, FlightResult* result, std::string* error) {
  *result = FlightResult{};
  // The ranges of docs/scenario-format.md, checked again for scenarios built
  // in code: tick_timing() turns them into integer counts.
  if (!(scenario.camera.fps_hz >= kMinScenarioFps_hz && scenario.camera.fps_hz <= kMaxScenarioFps_hz)) {
    *error = "camera fps=" + std::to_string(scenario.camera.fps_hz) + " is outside [1, 1000] Hz";
    return false;
  }
  if (!(scenario.max_duration_s > 0.0 && scenario.max_duration_s <= kMaxScenarioDuration_s)) {
    *error = "timeout_s " + std::to_string(scenario.max_duration_s) + " is outside (0, 86400] s";
    return false;
  }
  if (!(options.vehicle.step_s > 0.0 && options.vehicle.step_s <= 1.0)) {
    *error = "vehicle model step_s is outside (0, 1] s";
    return false;
  }
  World world = scenario.world;
  world.textures_dir = options.textures_dir;
  WorldRenderer renderer;
  if (!renderer.init(world, scenario.camera.width_px, scenario.camera.height_px, scenario.camera.fov_diag_deg, error))
    return false;
  if (scenario.waypoints_ned.empty()) {
    *error = "scenario has no waypoint";
    return false;
  }

  QuadrotorModel model(options.vehicle);
  model.reset(initial_state(scenario));
  ModelVehicle vehicle(model);
  // The firmware's telemetry, streaming from kTelemetryLead_s before the
  // first frame (docs/sensor-errors.md, "Where the errors apply").
  const std::string errors_problem = sensor_error_model_problem(options.sensor_errors);
  if (!errors_problem.empty()) {
    *error = "sensor-error model: " + errors_problem;
    return false;
  }
  TelemetryFeed feed(options.sensor_errors, mix_seed(world.seed, kTelemetrySeedRole),
                     -static_cast<std::int64_t>(kTelemetryLead_s * 1e6));
  if (options.telemetry) {
    feed.add_truth(model.vehicle_state());
    vehicle.feed = &feed;
  }
  hal::sim::SimAutopilot autopilot(vehicle);
  PrerenderedFrames frames(scenario.camera.width_px, scenario.camera.height_px);
  hal::SteppedClock schedule_clock;
  hal::sim::SimCamera camera(frames, schedule_clock);
  // Every flight goes through the fault driver (without injections it only
  // records the fault state machine); the task timer is its own.
  FlightFaultDriver faults(options.faults, camera, mix_seed(world.seed, 0xFA017), options.real_task_timer);
  vehicle.faults = &faults;
  FlightSink sink;
  fw::DetectionApp app(schedule_clock, faults.task_timer());
  fw::AppConfig config = flight_app_config(scenario, options.app);
  if (options.keep_motion) config.motion_enabled = options.app.motion_enabled;
  // The host's task times are not the board's: only an injected overrun is
  // a symptom here, so a flight is the same on a loaded machine.
  config.faults.react_to_overruns = false;
  for (const FaultInjection& f : options.faults)
    if (f.kind == InjectedFault::kDetectOverrun) config.faults.react_to_overruns = true;
  if (!app.init(config, &faults.camera(), &autopilot, &sink, &faults)) {
    *error = "start-up failed: " + app_refusal(config, app.error());
    return false;
  }
  if (options.memory_map_out != nullptr) app.print_memory_map(options.memory_map_out);
  TruthObstacleSource truth(world, options.intruder_objects, options.static_objects);
  if (options.truth_tracks) app.set_obstacle_source(&truth);
  if (!load_mission(scenario, &app)) {
    *error = "the app refused the mission";
    return false;
  }

  EventLog log(&result->events, options.event_log);
  prepare_outcomes(scenario, world, result);
  FlightLoop loop{scenario, options, world, renderer, model, frames, schedule_clock, sink, app, log, result,
                  tick_timing(scenario, options), OutcomeCheck(scenario, options.vehicle), world.seed};
  loop.faults = &faults;
  loop.autopilot = &autopilot;
  loop.vehicle = &vehicle;
  for (std::size_t i = 0; i < app.scheduler().task_count(); ++i)
    if (std::string(app.scheduler().task(i).name) == "plan") loop.plan_task_index = int(i);
  // The outcome check ends the flight by its timeout at the latest; the
  // tick count is a bound on the loop, one tick past it.
  for (int tick = 0; tick <= loop.timing.max_ticks; ++tick)
    if (!loop.run_tick(tick)) break;
  frames.finish();
  result->end = loop.outcome.end();
  result->success = is_success(result->end);
  result->app_counters = app.counters();
  result->nav_counters = app.navigator().counters();
  result->autopilot_failsafes = autopilot.failsafes();
  if (options.telemetry && options.keep_samples) result->telemetry = feed.rows();
  if (app.planner() != nullptr) {
    result->planner_counters = app.planner()->counters();
    result->tree_node_capacity = cap::kMaxTreeNodes;
  }
  collect_task_times(app.scheduler(), result);
  return true;
}

}  // namespace loom::host
