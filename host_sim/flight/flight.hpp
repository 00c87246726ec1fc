// One closed-loop flight: the unmodified firmware app
// (firmware/detection_app with navigation on) flies a Scenario.
//
//   world + vehicle pose --WorldRenderer--> frame --SimCamera-->  app
//   QuadrotorModel <--SimAutopilot <-- velocity setpoints  <----  app
//
// Its time (a stepped schedule clock, the model's 5 ms steps, no task ever
// skipped: deterministic for a scenario and its seed):
// docs/closed-loop.md, "Time and determinism"; the truth it keeps (the end
// by the one outcome check, flags credited to the nearest object in the
// ROI within detection_range_m, objects encountered):
// docs/closed-loop.md, "Truth kept by a flight".
// Host tool (std::vector for the trajectory and the log).
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "algo/avoidance/avoidance_navigator.hpp"
#include "firmware/app_config.hpp"
#include "firmware/detection_app.hpp"
#include "firmware/scheduler.hpp"
#include "host_sim/flight/fault_injection.hpp"
#include "host_sim/flight/flight_world.hpp"
#include "host_sim/flight/frame_cache.hpp"
#include "host_sim/flight/quadrotor_model.hpp"
#include "host_sim/flight/scenario.hpp"
#include "hal/sim/telemetry_csv.hpp"
#include "host_sim/telemetry/sensor_error_model.hpp"

namespace loom::host {

struct FlightOptions {
  std::string textures_dir;          // "" = procedural textures
  fw::AppConfig app{};               // size, rate and navigation are set from the scenario
  QuadrotorParams vehicle{};
  double detection_range_m = 8.0;    // attribution of flags to objects (see above)
  bool keep_samples = true;          // trajectory (one sample per tick) and telemetry
  // The firmware is told the telemetry a companion would receive, through
  // this sensor-error model (on by default; docs/sensor-errors.md, "Where
  // the errors apply"); telemetry = false hands it the truth (diagnostics).
  bool telemetry = true;
  SensorErrorModel sensor_errors;
  std::FILE* event_log = nullptr;    // events as they happen (also kept in FlightResult::events)
  // Encounters (docs/closed-loop.md): the world objects whose safety zone
  // is measured (the intruders; empty: none), its radius from the object's
  // surface to the vehicle's centre (SafetyConfig: vehicle radius + margin),
  // and --truth-tracks: the planner's moving obstacles from these objects'
  // true states instead of the interim track adapter.
  std::vector<std::size_t> intruder_objects;
  std::vector<std::size_t> static_objects;  // --truth-tracks: also given to the planner as truth
  double safety_radius_m = 0.8;
  bool truth_tracks = false;
  // Keep app.motion_enabled (flight_app_config turns the motion tasks off).
  bool keep_motion = false;
  // Where to print the app's memory map after start-up (null: nowhere).
  std::FILE* memory_map_out = nullptr;
  // Faults injected into the simulation port (docs/faults.md, "Injection").
  std::vector<FaultInjection> faults;
  // false: task durations are the injected overruns only (the fault
  // campaign: no overrun of a loaded host is mistaken for an injected one);
  // the budget report then shows 0 us.
  bool real_task_timer = true;
  // Frames shared with the other flights of the same world (the policies
  // of an encounter; frame_cache.hpp): reused where this flight flies a
  // pose one of them flew, kept for them otherwise. nullptr: every frame
  // is rendered.
  FrameCache* frame_cache = nullptr;
};

// The planner's model of the simulated vehicle (quadrotor_model.hpp: 12 deg
// of tilt, ~2 m/s^2 and ~3.6 m/s; 0.7 m/s vertical through a 0.71 s lag),
// the scenario's cruise speed and the body's radius for the safety zone.
void set_planner_vehicle_model(const Scenario& scenario, fw::PlanningConfig* planning);
// The scenario's world as the planner's airspace: indoors the room less a
// body's margin (floor to ceiling, wall to wall), outdoors the ground to 10 m.
void set_planner_airspace(const Scenario& scenario, fw::PlanningConfig* planning);
// Both of the above, when the app's decision policy runs the planner (a
// campaign or a single flight with --policy reactive_only or full).
void set_planner_for_scenario(const Scenario& scenario, fw::AppConfig* app);

struct FlightSample {
  double t_s = 0.0;
  double position_ned_m[3] = {0, 0, 0};
  double velocity_ned_mps[3] = {0, 0, 0};
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  NavPhase phase = NavPhase::kIdle;
  bool obstacle = false;  // the detector's flag this tick
  // Truth and the detector's view this tick (for frames.csv and tuning).
  int nearest_object = -1;          // nearest object in the ROI within detection_range_m
  double nearest_distance_m = -1.0;
  int keypoints = 0, kept = 0;
  double ttc_s = -1.0, margin = 0.0, ratio_c = 0.0, relative_ratio_c = 0.0;
  ExpansionTrigger trigger = ExpansionTrigger::kNone;
};

struct ObstacleOutcome {
  int object_index = 0;
  ObstacleClass obstacle_class = ObstacleClass::kObstacle;
  bool untextured = false;
  bool test_obstacle = true;   // "situated in the path" (scenario flag)
  bool encountered = false;    // was in the ROI within detection_range_m
  bool detected = false;       // a flag was credited to it
  double detection_distance_m = -1.0;  // camera to surface at the first credited flag
  double detection_t_s = -1.0;
  bool hit = false;            // the body entered its volume
};

struct FlightResult {
  FlightEnd end = FlightEnd::kTimeout;
  bool success = false;  // goal reached / hover held, without a collision
  double duration_s = 0.0;
  int frames = 0;
  int obstacle_frames = 0;
  int false_alarm_frames = 0;  // flags with no object in the ROI within range
  std::vector<FlightSample> samples;
  std::vector<hal::sim::TelemetrySample> telemetry;  // what the firmware received (keep_samples)
  std::vector<std::string> events;
  std::vector<ObstacleOutcome> obstacles;
  fw::AppCounters app_counters{};
  NavigatorCounters nav_counters{};
  // Per task (table order): name and statistics, against its budget.
  struct TaskTimes {
    const char* name = "";
    std::int64_t budget_us = 0;
    fw::TaskStats stats{};
  };
  std::vector<TaskTimes> tasks;
  // Encounters: the least distance from an intruder's surface to the
  // vehicle's centre over every model step, whether it was below
  // FlightOptions::safety_radius_m, the flown length, the plan task's run
  // times (host timer, ms), the tree's largest use and the planner's counters.
  double min_separation_m = 1e9;
  bool safety_violated = false;
  double path_length_m = 0.0;
  std::vector<double> plan_times_ms;
  int max_tree_nodes_used = 0;
  int tree_node_capacity = 0;
  ExecutionCounters planner_counters{};
  // Every tick: the fault state machine's faults, its reaction, the
  // setpoint sent and the simulated autopilot's failsafe (docs/faults.md).
  std::vector<FaultTick> fault_ticks;
  std::uint32_t autopilot_failsafes = 0;
  double render_wall_s = 0.0;  // the simulator's share of the wall time
  double app_wall_s = 0.0;     // the firmware's share
};

// Flies `scenario`; false (with a reason) only when it cannot start
// (renderer or app start-up refused). A collision or a timeout is a result.
bool fly_scenario(const Scenario& scenario, const FlightOptions& options, FlightResult* result, std::string* error);

// The app configuration a scenario flies with (camera size and rate,
// navigation on, cruise speed, no task ever skipped).
fw::AppConfig flight_app_config(const Scenario& scenario, const fw::AppConfig& base);

}  // namespace loom::host
