// ExecutionLoop, Algorithm 2 of seed 001, section III.3 (after Kuwata et
// al. 2009), as a pure step function: one call per control tick, the
// vehicle's state and the obstacles' predictions in, a velocity setpoint
// and a status out.
//
//   2:     predict the collision up to dt_m        predict_collision on the committed path
//   3-5:   if it is close to the start: reactive   step: time <= reactive_time_s -> kReactive
//   6-7:   else TreeExpand                         plan(): from the state after the command latency
//   8-9:   no feasible path: TreeExpand again      up to max_plan_attempts_per_step, then kNoPath
//   11:    update the UAV's and the obstacles' states, re-simulate the new
//          path from the updated position to the goal and check it
//                                                  the next step(): the pending path, new state
//   12-13: violated: TreeExpand again              kReplanned, up to max_recheck_retries
//   15:    else send the path                      kCommitted: it becomes the committed path
//   19:  until the waypoint sequence is finished  waypoints advance within waypoint_tolerance_m; kDone
//
// Under uncertainty (docs/planning.md section 10): a predicted entry into
// an obstacle's zone is a collision for lines 3-9 only when its
// probability (collision_probability.hpp) is at least act_probability;
// and a held vehicle with nothing likely ahead takes the mission's segment
// again when that is clear too (no plan needed to leave a hold).
//
// Choices and departures:
// - Between waypoints the committed path starts as the straight segment to
//   the next waypoint (the mission's own path); TreeExpand runs only when a
//   collision is predicted on the committed path or there is none, as the
//   seed says ("generates a new trajectory when UAV and estimated obstacle
//   path interferes"). The plan's goal is the current waypoint.
// - The seed reads line 3 as "if a collision is predicted then plan,
//   otherwise (if close) react". Here both are conditions on one predicted
//   collision: closer than reactive_time_s (the time to stop, see
//   collision_prediction.hpp) reacts, farther plans. "Close to the start
//   location" is read in time, which is distance over the closing speed.
// - Line 11's "updated states" arrive with the next tick, so the check of a
//   new path is done at the next step() with the state and the obstacles of
//   then, and a path is only flown after it passed that check. Meanwhile the
//   vehicle keeps the current command (the committed path, or the held
//   setpoint); the plan starts from where that command takes it after
//   command_latency_s, as in Kuwata (planning from the predicted state).
// - The reactive action (line 5) brakes horizontally and climbs at the
//   climb limit ("such as climbing up"), or descends when the obstacle is
//   predicted above the vehicle; the side with too little room to the
//   height limits (reactive_min_room_m) is not taken when the other has
//   more. It drops the committed path: the next steps plan from there.
// - Retries are bounded (max_plan_attempts_per_step, max_recheck_retries);
//   after the last failed recheck the loop reacts instead of looping on
//   line 13 forever.
// - More obstacles than cap::kMaxPlanningObstacles: the nearest are kept,
//   the rest counted (ExecutionCounters::obstacles_dropped).
// Storage: all in the object, fixed capacity; no clocks: time is the
// caller's (the obstacles are given at the tick's time, t = 0 for them).
#pragma once
#include <cstdint>

#include "algo/planning/cl_rrt.hpp"
#include "algo/planning/collision_prediction.hpp"
#include "algo/planning/collision_probability.hpp"

namespace loom {

enum class ExecutionStatus : std::uint8_t {
  kIdle,        // no mission loaded
  kFollowing,   // the committed path, no collision predicted within the horizon
  kPlanned,     // a new path waits for its check at the next step (line 11)
  kCommitted,   // a new path passed that check and is flown from now (line 15)
  kReplanned,   // the check failed: planned again (lines 12-13)
  kReactive,    // a collision close ahead: brake and climb/descend (line 5)
  kNoPath,      // TreeExpand found no path in its budget (lines 8-9, bounded)
  kDone,        // the waypoint sequence is finished (line 19)
};
const char* to_string(ExecutionStatus s);

// What this tick's setpoint flies (for the decision layer,
// algo/planning/decision.hpp): the mission's own straight segment, a path
// TreeExpand made and the check of line 11 passed, or a held setpoint
// (the reactive action of line 5, or the hold while no path is committed).
enum class ExecutionCommand : std::uint8_t { kNone, kMissionSegment, kPlannedPath, kReactiveHold };
const char* to_string(ExecutionCommand c);

struct ExecutionConfig {
  // From the setpoint leaving here to the autopilot acting on it (s): one
  // 10 Hz control tick.
  float command_latency_s = 0.1f;
  // dt_m and the reactive threshold (s); <= 0: derived from the vehicle limits
  // (default_prediction_horizon_s, default_reactive_time_s).
  float prediction_horizon_s = 0.0f;
  float reactive_time_s = 0.0f;
  float waypoint_tolerance_m = 1.0f;  // not below ClRrtConfig::arrival_radius_m
  // Vertical room (m) the reactive climb or descent wants before the height
  // limit: half a second at the climb limit plus the vehicle.
  float reactive_min_room_m = 1.5f;
  int edge_budget_per_plan = 400;       // TreeExpand's budget (edge simulations)
  int max_plan_attempts_per_step = 2;   // lines 8-9, bounded
  int max_recheck_retries = 3;          // lines 12-13, bounded
  std::uint32_t seed = 1;               // the planner's ParkMiller seed (reset at load_mission)
  // false: lines 6-17 are left out, the loop only predicts and reacts (a
  // collision within the whole horizon climbs or descends; none flies the
  // mission's segment): the "reactive only" policy of the encounters
  // comparison (docs/closed-loop.md).
  bool tree_expand_enabled = true;
  // The decision under uncertainty (algo/planning/collision_probability.hpp,
  // docs/planning.md section 10): an obstacle's predicted entry into the
  // safety zone (inflated by its spread) is acted on, by a plan or the
  // reactive action, only when the probability that it really enters the
  // zone (vehicle radius + margin + its radius, the centre's spread
  // unscaled) on the predicted trajectory is at least this. 0.05: one
  // threat in twenty left to the next tick, when the spread is what the
  // states claim (their consistency: docs/obstacle-state.md); below it the
  // tick keeps its command and predicts again 0.1 s later with a smaller
  // spread. 0: every predicted entry is acted on (the zone alone).
  float act_probability = 0.05f;
};

struct ExecutionCounters {
  int plans = 0;             // TreeExpand runs
  int plan_failures = 0;     // runs that found no path
  int replans = 0;           // runs caused by a failed check (line 13)
  int check_failures = 0;    // failed checks of a new path (line 12)
  int commits = 0;           // paths sent (line 15)
  int reactive_actions = 0;  // line 5
  int reactive_level_offs = 0;  // a reactive climb or descent ended at its height limit
  int limit_replans = 0;        // a limit or the geofence close ahead on the path: replanned instead of reacting
  int waypoints_reached = 0;
  int tree_full_events = 0;
  int obstacles_dropped = 0;
  int zone_reliefs = 0;      // still obstacles whose zone held the vehicle, shrunk to its distance (predicted_obstacle.hpp)
  int truncated_checks = 0;  // a check that ran out of trajectory samples before the goal
  int unlikely_entries = 0;  // a predicted zone entry below act_probability: not acted on
  int mission_resumes = 0;   // held with nothing likely ahead: the mission's segment taken again
};

struct ExecutionOutput {
  ExecutionStatus status = ExecutionStatus::kIdle;
  NedVelocity velocity_setpoint;  // for this tick
  bool has_reference = false;     // following a path: the reference point tracked
  NedPoint reference_point;
  CollisionPrediction prediction;  // line 2 (or the check of line 11)
  CollisionRisk risk;              // line 2: the largest over the obstacles, and which
  int risk_obstacle_index = -1;
  ExpandReport last_expand;        // this step's TreeExpand, when one ran
  int waypoint_index = 0;
  ExecutionCommand command = ExecutionCommand::kNone;
};

struct CommittedPath {
  PlannedPath path;
  int reference_index = 0;  // the reference point being tracked
};

class ExecutionLoop {
 public:
  ExecutionLoop(const VehicleModel& model, const ClRrtConfig& planner, const ExecutionConfig& config,
                const SafetyConfig& safety, const Airspace& airspace);

  // The waypoint sequence (at most cap::kMaxMissionWaypoints; false when
  // longer or empty). The committed path becomes the segment to the first.
  bool load_mission(const VehicleState& state, Span<const NedPoint> waypoints);
  ExecutionOutput step(const VehicleState& state, Span<const PredictedObstacle> obstacles);

  const ExecutionCounters& counters() const { return counters_; }
  bool has_committed() const { return has_committed_; }
  const CommittedPath& committed() const { return committed_; }
  bool has_pending() const { return has_pending_; }
  const PlannedPath& pending() const { return pending_; }
  int waypoint_index() const { return waypoint_index_; }
  float horizon_s() const { return horizon_s_; }
  float reactive_time_s() const { return reactive_time_s_; }
  const ClRrt& planner() const { return planner_; }
  // The obstacles the last step checked against (nearest first, zones
  // relieved): CollisionPrediction::obstacle_index points into these.
  Span<const PredictedObstacle> checked_obstacles() const {
    return Span<const PredictedObstacle>(obstacles_.data(), obstacles_.size());
  }

 private:
  void set_nominal_path(const VehicleState& state);
  NedVelocity current_command(const VehicleState& state) const;
  bool plan(const VehicleState& state, ExpandReport& report);
  void react(const VehicleState& state, const CollisionPrediction& p);
  CollisionPrediction check_pending(const VehicleState& state, bool& ok);
  // A predicted obstacle entry below act_probability is no collision (the
  // risk and its obstacle written); scratch_ holds the trajectory.
  void gate_by_risk(CollisionPrediction* p, CollisionRisk* risk, int* risk_index);
  // The mission's segment from here to the current waypoint, predicted:
  // no likely collision (gate_by_risk) within the horizon.
  bool mission_segment_clear(const VehicleState& state);

  VehicleModel model_;
  ClRrtConfig planner_config_;
  ExecutionConfig config_;
  SafetyConfig safety_;
  Airspace airspace_;
  float horizon_s_ = 0.0f;
  float reactive_time_s_ = 0.0f;
  ClRrt planner_;
  ParkMiller rng_;
  FixedVector<NedPoint, cap::kMaxMissionWaypoints> waypoints_;
  int waypoint_index_ = 0;
  bool loaded_ = false;
  CommittedPath committed_;
  bool has_committed_ = false;
  PlannedPath pending_;
  bool has_pending_ = false;
  bool committed_is_plan_ = false;  // the committed path came from TreeExpand (not the mission segment)
  bool reacting_ = false;           // the held setpoint is line 5's reactive action
  int recheck_retries_ = 0;
  NedVelocity hold_command_;
  ObstacleSet obstacles_;
  Trajectory scratch_;
  ExecutionCounters counters_;
};

}  // namespace loom
